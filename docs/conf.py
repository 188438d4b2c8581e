# Sphinx configuration: builds the manual page of ogrfocusline from
# ogrfocusline.rst (sphinx-build -b man docs <dir>), as GDAL does for its
# programs.
project = "focusline"
author = "the focusline developers"
version = release = "0.1.0"
master_doc = "index"
source_suffix = {".rst": "restructuredtext"}
exclude_patterns = ["_build", "scripts"]
man_pages = [
    ("ogrfocusline", "ogrfocusline",
     "warp OGR datasets along a route with the Focus Line distortion",
     [author], 1),
]

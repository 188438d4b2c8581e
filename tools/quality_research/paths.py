"""Where the research scripts find the data, the library and their output."""
import os

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
SHARED = os.environ.get("FOCUSLINE_SHARED_DATA", os.path.join(ROOT, "..", "shared", "data"))
LIBRARY = os.environ.get("FOCUSLINE_LIBRARY", os.path.join(ROOT, "build", "src", "libfocusline.so"))
OUT = os.environ.get("FOCUSLINE_RESEARCH_OUT", os.path.join(ROOT, "build", "quality_research"))
os.makedirs(os.path.join(OUT, "routes"), exist_ok=True)
os.makedirs(os.path.join(OUT, "cache"), exist_ok=True)

#!/usr/bin/python3
"""A generated acute turn for the wedge experiment (wedge_term.patch): a
route of two straight arms meeting at `alpha` degrees at (500000, 5800000)
in EPSG:25833, and a street every 7 m around it, vertices every 5 m.
With `chamfer <cut>` the corner is cut between the arms' points <cut> m
from the apex; with `round <radius>` it is an arc of that radius tangent
to both arms, in 6 segments (docs/quality.md, "Acute turns").

    /usr/bin/python3 wedge_data.py <alpha> <out.gpkg> [<arm length, m>]
        [chamfer <cut> | round <radius>]
"""
import sys, math
from osgeo import ogr, osr
alpha=float(sys.argv[1]); path=sys.argv[2]; arm=float(sys.argv[3]) if len(sys.argv)>3 else 150.0
corner=sys.argv[4] if len(sys.argv)>5 else "sharp"; size=float(sys.argv[5]) if len(sys.argv)>5 else 0.0
srs=osr.SpatialReference(); srs.ImportFromEPSG(25833)
ds=ogr.GetDriverByName("GPKG").CreateDataSource(path)
x0,y0=500000.0,5800000.0
r=ds.CreateLayer("route",srs,ogr.wkbLineString)
g=ogr.Geometry(ogr.wkbLineString)
# come in from the west along a line at angle +alpha/2 ... apex at (x0,y0), bisector pointing east
a=math.radians(alpha/2)
g.AddPoint_2D(x0+arm*math.cos(a), y0+arm*math.sin(a))
if corner=="chamfer":
    g.AddPoint_2D(x0+size*math.cos(a), y0+size*math.sin(a))
    g.AddPoint_2D(x0+size*math.cos(a), y0-size*math.sin(a))
elif corner=="round":
    # the arc's centre on the bisector, its ends where it touches the arms
    cx=x0+size/math.sin(a); d=size/math.tan(a)
    a0=math.atan2(d*math.sin(a), x0+d*math.cos(a)-cx)
    for k in range(7):
        t=a0+2.0*(math.pi-a0)*k/6.0
        g.AddPoint_2D(cx+size*math.cos(t), y0+size*math.sin(t))
else:
    g.AddPoint_2D(x0,y0)
g.AddPoint_2D(x0+arm*math.cos(a), y0-arm*math.sin(a))
f=ogr.Feature(r.GetLayerDefn()); f.SetGeometry(g); r.CreateFeature(f)
s=ds.CreateLayer("streets",srs,ogr.wkbLineString)
# a grid of streets every 7 m, 300 m square around the apex
for k in range(-43,44):
    for horiz in (0,1):
        g=ogr.Geometry(ogr.wkbLineString)
        for j in range(0,61):
            t=-150+j*5.0
            if horiz: g.AddPoint_2D(x0-100+t+150, y0+k*7.0+0.5)
            else: g.AddPoint_2D(x0+k*7.0+0.5+50, y0+t)
        f=ogr.Feature(s.GetLayerDefn()); f.SetGeometry(g); s.CreateFeature(f)

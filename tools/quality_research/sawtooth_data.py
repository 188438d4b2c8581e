#!/usr/bin/python3
"""A generated route of acute turns for the zoom of docs/quality.md ("Acute
turns"): a sawtooth route of n arms of 300 m (n - 1 turns of 60 degrees)
from (500000, 5800000) in EPSG:25833, and a grid of streets every 10 m
around it, vertices every 5-7 m.

    /usr/bin/python3 sawtooth_data.py <n> <out.gpkg>
"""
import sys, math
from osgeo import ogr, osr
n=int(sys.argv[1]); path=sys.argv[2]
srs=osr.SpatialReference(); srs.ImportFromEPSG(25833)
ds=ogr.GetDriverByName("GPKG").CreateDataSource(path)
x0,y0=500000.0,5800000.0
r=ds.CreateLayer("route",srs,ogr.wkbLineString)
g=ogr.Geometry(ogr.wkbLineString)
# turns of 60 degrees, arms of 300 m
a=math.radians(30); arm=300.0
x=x0
for k in range(n+1):
    g.AddPoint_2D(x, y0 + (arm*math.cos(a) if k%2 else 0.0))
    x += arm*math.sin(a)
f=ogr.Feature(r.GetLayerDefn()); f.SetGeometry(g); r.CreateFeature(f)
s=ds.CreateLayer("streets",srs,ogr.wkbLineString)
W=x-x0
for k in range(0,int(W/10)+1):
    g=ogr.Geometry(ogr.wkbLineString)
    for j in range(0,61): g.AddPoint_2D(x0+k*10.0+0.5, y0-50+j*(arm+100)/60)
    f=ogr.Feature(s.GetLayerDefn()); f.SetGeometry(g); s.CreateFeature(f)
for k in range(0,int((arm+100)/10)+1):
    g=ogr.Geometry(ogr.wkbLineString)
    for j in range(0,int(W/5)+1): g.AddPoint_2D(x0+j*5.0, y0-50+k*10.0+0.5)
    f=ogr.Feature(s.GetLayerDefn()); f.SetGeometry(g); s.CreateFeature(f)

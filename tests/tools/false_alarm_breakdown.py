#!/usr/bin/env python3
"""False-alarm breakdown of a `skyray run` on a simulated dataset.

  tests/tools/false_alarm_breakdown.py <dataset-dir> <run-dir> [all]

For every satellite-epoch the truth calls LOS but the run calls NLOS (or, with
`all`, every satellite-epoch), marches the ray from the true antenna position
(truth/truth.csv) and prints the nearest *static* object of sim/objects.csv to it.
A false alarm with no static object within 1.5 m was caused by a moving object's
trail (buses are not in objects.csv); one within a few tenths of a metre is a ray
grazing a roof or facade edge. The last line counts them by kind ('none' = movers).
"""
import collections
import csv
import math
import re
import sys

d, r = sys.argv[1], sys.argv[2]
want='all' if len(sys.argv) > 3 and sys.argv[3] == 'all' else 'fa'
a=6378137.0; f=1/298.257223563; e2=f*(2-f)
def ecef(lat,lon,h):
    la,lo=math.radians(lat),math.radians(lon); N=a/math.sqrt(1-e2*math.sin(la)**2)
    return ((N+h)*math.cos(la)*math.cos(lo),(N+h)*math.cos(la)*math.sin(lo),(N*(1-e2)+h)*math.sin(la))
import re
y=open(f'{d}/dataset.yaml').read()
m=re.search(r'enu_origin: \{lat_deg: ([-\d.]+), lon_deg: ([-\d.]+), height_m: ([-\d.]+)',y)
lat0,lon0,h0=map(float,m.groups()); o=ecef(lat0,lon0,h0)
la,lo=math.radians(lat0),math.radians(lon0)
def enu(lat,lon,h):
    p=ecef(lat,lon,h); dx=[p[i]-o[i] for i in range(3)]
    E=-math.sin(lo)*dx[0]+math.cos(lo)*dx[1]
    N=-math.sin(la)*math.cos(lo)*dx[0]-math.sin(la)*math.sin(lo)*dx[1]+math.cos(la)*dx[2]
    U=math.cos(la)*math.cos(lo)*dx[0]+math.cos(la)*math.sin(lo)*dx[1]+math.sin(la)*dx[2]
    return E,N,U
tr={}
for row in csv.DictReader(open(f'{d}/truth/truth.csv')): tr[round(float(row['t']),1)]=enu(float(row['lat_deg']),float(row['lon_deg']),float(row['height_m']))
objs=[]
for row in csv.DictReader(open(f'{d}/sim/objects.csv')):
    fp=[tuple(map(float,p.split())) for p in row['footprint_enu_m'].split(';')]
    objs.append((row['kind'],float(row['z_bottom_m']),float(row['z_top_m']),fp))
def segdist(px,py,ax,ay,bx,by):
    vx,vy=bx-ax,by-ay; t=max(0,min(1,((px-ax)*vx+(py-ay)*vy)/(vx*vx+vy*vy+1e-12)))
    return math.hypot(px-ax-t*vx,py-ay-t*vy)
def inside(px,py,fp):
    c=False
    for i in range(len(fp)):
        x1,y1=fp[i];x2,y2=fp[(i+1)%len(fp)]
        if (y1>py)!=(y2>py) and px<(x2-x1)*(py-y1)/(y2-y1+1e-15)+x1: c=not c
    return c
def pdist(px,py,pz,ob):
    k,zb,zt,fp=ob
    dh=0 if inside(px,py,fp) else min(segdist(px,py,*fp[i],*fp[(i+1)%len(fp)]) for i in range(len(fp)))
    dz=max(0,zb-pz,pz-zt)
    return math.hypot(dh,dz)
truth={}
for row in csv.DictReader(open(f'{d}/truth/nlos.csv')): truth[(round(float(row['t']),1),row['sat'])]=row
out=collections.Counter()
for row in csv.DictReader(open(f'{r}/sats.csv')):
    k=(round(float(row['t']),1),row['sat'])
    if k not in truth: continue
    det=row['class'] in ('NLOS_CORRECTED','NLOS_DEWEIGHTED')
    if want=='fa' and not (truth[k]['los']=='1' and det): continue
    A=tr.get(k[0]);
    if A is None: continue
    az,el=math.radians(float(row['az_deg'])),math.radians(float(row['el_deg']))
    u=(math.sin(az)*math.cos(el),math.cos(az)*math.cos(el),math.sin(el))
    best=(99,None,None)
    near=[ob for ob in objs if min(math.hypot(p[0]-A[0],p[1]-A[1]) for p in ob[3])<260]
    s=0.5
    while s<250:
        P=(A[0]+u[0]*s,A[1]+u[1]*s,A[2]+u[2]*s)
        if P[2]>70: break
        for ob in near:
            if P[2]>ob[2]+2: continue
            dd=pdist(*P,ob)
            if dd<best[0]: best=(dd,ob[0],s)
        s+=0.25
    cls='none' if best[0]>1.5 else best[1]
    out[cls]+=1
    print(f"{k[0]:6.1f} {k[1]} az {float(row['az_deg']):6.1f} el {float(row['el_deg']):5.1f} {row['class']:16s} nearest static {best[0]:5.2f} m ({best[1]}) at {best[2]}")
print(dict(out))

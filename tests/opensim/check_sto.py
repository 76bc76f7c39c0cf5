#!/usr/bin/env python3
"""check_sto.py FILE.sto MODEL.osim: exit 0 if FILE parses by OpenSim's
storage (version 1) rules and its coordinate columns are MODEL's coordinates.

The rules, as opensim-core's STOFileAdapter / DelimFileAdapter read a .sto
(OpenSim/Common/STOFileAdapter.cpp): header lines up to a line
"endheader", key=value pairs among them (version=1, nRows, nColumns,
inDegrees=yes|no); then one tab-separated line of column labels, the first
"time"; then nRows rows of nColumns numbers each, time increasing."""
import sys
import xml.etree.ElementTree as ET


def fail(msg):
    print("# %s: %s" % (sys.argv[1], msg))
    sys.exit(1)


lines = open(sys.argv[1]).read().split("\n")
if lines and lines[-1] == "":
    lines.pop()
try:
    end = next(i for i, l in enumerate(lines) if l.strip() == "endheader")
except StopIteration:
    fail("no endheader line")
head = {}
for l in lines[:end]:
    if "=" in l:
        k, v = l.split("=", 1)
        head[k.strip()] = v.strip()
if head.get("version") != "1":
    fail("version=%r, expected 1" % head.get("version"))
for k in ("nRows", "nColumns", "inDegrees"):
    if k not in head:
        fail("header has no %s" % k)
if head["inDegrees"] not in ("yes", "no"):
    fail("inDegrees=%r" % head["inDegrees"])
labels = lines[end + 1].split("\t")
rows = lines[end + 2:]
if labels[0] != "time":
    fail("first label %r, expected time" % labels[0])
if len(set(labels)) != len(labels):
    fail("repeated labels")
if int(head["nColumns"]) != len(labels):
    fail("nColumns=%s but %d labels" % (head["nColumns"], len(labels)))
if int(head["nRows"]) != len(rows):
    fail("nRows=%s but %d rows" % (head["nRows"], len(rows)))
last = None
for i, r in enumerate(rows):
    f = r.split("\t")
    if len(f) != len(labels):
        fail("row %d has %d fields, expected %d" % (i + 1, len(f), len(labels)))
    try:
        v = [float(x) for x in f]
    except ValueError:
        fail("row %d: a field is not a number" % (i + 1))
    if last is not None and v[0] <= last:
        fail("row %d: time does not increase" % (i + 1))
    last = v[0]

coords = {c.get("name") for c in ET.parse(sys.argv[2]).getroot().iter("Coordinate")}
used = set()
for l in labels[1:]:
    base = l
    for sfx in ("_vel", "_acc", "_moment", "_force", "_speed", "_u"):
        if l.endswith(sfx):
            base = l[: -len(sfx)]
            break
    if base not in coords:
        fail("column %r is not a coordinate of %s" % (l, sys.argv[2]))
    used.add(base)
want = {"pelvis_tx", "pelvis_ty", "pelvis_tilt", "hip_flexion_r", "knee_angle_r", "ankle_angle_r"}
if used != want:
    fail("coordinates %s, expected %s" % (sorted(used), sorted(want)))

#!/usr/bin/env python3
"""The output formats checked with real libraries, on the club example's sweep and a flight:
GeoJSON against RFC 7946's rules (the `geojson` package's validation, then shapely: valid
geometries, closed counterclockwise exterior rings, longitude first near the pad); KML parsed
as XML (lxml) with every element in the OGC KML 2.2 namespace and among the schema's element
names, and read by fastkml; CSV read back with Python's csv reader and compared number by
number with the NDJSON of the same request.

    python3 clients/web/tests/check_formats.py --binary target/release/hpr
"""

import argparse
import csv
import io
import json
import os
import subprocess
import sys

import fastkml
import geojson
from lxml import etree
from shapely.geometry import LinearRing, shape

HERE = os.path.dirname(os.path.abspath(__file__))
CLUB = os.path.join(HERE, "..", "..", "..", "service", "examples", "sweeps", "club.json")
# The elements hpr writes, each an element of the OGC KML 2.2 schema (ogckml22.xsd, OGC 07-147r2).
KML_ELEMENTS = {"kml", "Document", "Folder", "Placemark", "name", "description", "visibility", "Style",
                "LineStyle", "PolyStyle", "IconStyle", "color", "width", "scale", "fill", "styleUrl",
                "ExtendedData", "Data", "value", "Point", "LineString", "Polygon", "outerBoundaryIs",
                "LinearRing", "coordinates", "altitudeMode", "tessellate"}
results = []


def check(name, ok, detail=""):
    results.append(bool(ok))
    print(("ok   " if ok else "FAIL ") + name + (f": {detail}" if detail else ""), flush=True)


def run(binary, args):
    return subprocess.run([binary] + args, capture_output=True, check=True, timeout=300).stdout


def check_geojson(name, text, site):
    doc = geojson.loads(text)
    check(f"{name}: geojson validates", doc.is_valid, "" if doc.is_valid else str(doc.errors()))
    bad, rings = [], 0
    for f in doc["features"]:
        g = f["geometry"]
        if g is None:
            continue
        s = shape(g)
        if not s.is_valid:
            bad.append(f["properties"].get("kind"))
        if g["type"] == "Polygon":
            for k, ring in enumerate(g["coordinates"]):
                rings += 1
                r = LinearRing(ring)
                if ring[0] != ring[-1] or r.is_ccw != (k == 0):
                    bad.append(f["properties"].get("kind") + " ring")
        # Longitude first: every point within a few km of the pad in [lon, lat] order.
        for pos in (g["coordinates"] if g["type"] == "LineString" else [g["coordinates"]] if g["type"] == "Point" else g["coordinates"][0]):
            if abs(pos[0] - site[0]) > 0.2 or abs(pos[1] - site[1]) > 0.2:
                bad.append("position " + str(pos[:2]))
                break
    check(f"{name}: shapely valid, rings closed and right-handed, longitude first", not bad, f"{rings} rings; " + ", ".join(bad[:5]))


def check_kml(name, data):
    root = etree.fromstring(data)
    ns = "{http://www.opengis.net/kml/2.2}"
    tags = {e.tag for e in root.iter()}
    foreign = sorted(t for t in tags if not t.startswith(ns) or t[len(ns):] not in KML_ELEMENTS)
    check(f"{name}: KML in the OGC namespace with the schema's element names", root.tag == ns + "kml" and not foreign, ", ".join(foreign))
    k = fastkml.KML.from_string(data)
    check(f"{name}: fastkml reads it", len(list(k.features)) == 1)


def numbers_equal(a, b):
    if a == "" or a is None:
        return b is None or b == ""
    return float(a) == float(b)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--binary", required=True)
    ap.add_argument("--out", default="target/web-test")
    a = ap.parse_args()
    os.makedirs(a.out, exist_ok=True)
    club = json.load(open(CLUB))
    club["runs"] = 300
    req = os.path.join(a.out, "club-300.json")
    json.dump(club, open(req, "w"))
    site = (-106.975, 32.99)

    check_geojson("sweep", run(a.binary, ["sweep", req, "--format", "geojson"]).decode(), site)
    check_geojson("flight", run(a.binary, ["fly", "--example", "hpr98-l", "--format", "geojson"]).decode(), site)
    check_kml("sweep", run(a.binary, ["sweep", req, "--format", "kml"]))
    check_kml("flight", run(a.binary, ["fly", "--example", "hpr98-l", "--format", "kml"]))

    # CSV against NDJSON: a flight's rows and events, a sweep's runs.
    nd = [json.loads(l) for l in run(a.binary, ["fly", "--example", "hpr54-j", "--rows-every", "0.5"]).decode().splitlines()]
    rows = list(csv.DictReader(io.StringIO(run(a.binary, ["fly", "--example", "hpr54-j", "--rows-every", "0.5", "--format", "csv"]).decode(), newline="")))
    lines = [l for l in nd if l["type"] in ("row", "event")]
    same = len(rows) == len(lines)
    for r, l in zip(rows, lines):
        same &= r["event"] == (l.get("event") or "")
        for k, v in l.items():
            if k in ("type", "event", "detail"):
                continue
            if isinstance(v, list):
                same &= all(numbers_equal(r[f"{k}[{i}]"], x) for i, x in enumerate(v))
            elif isinstance(v, str):
                same &= r[k] == v
            else:
                same &= numbers_equal(r[k], v)
    check("flight CSV round-trips to the NDJSON's numbers", same, f"{len(rows)} lines")
    nd = [json.loads(l) for l in run(a.binary, ["sweep", req]).decode().splitlines() if l.startswith('{"type":"run"')]
    runs = list(csv.DictReader(io.StringIO(run(a.binary, ["sweep", req, "--format", "csv"]).decode(), newline="")))
    same = len(runs) == len(nd)
    for r, l in zip(runs, nd):
        same &= int(r["index"]) == l["index"]
        for k, v in l["sampled"].items():
            same &= numbers_equal(r[k], v)
        for k, v in (l.get("summary") or {}).items():
            if isinstance(v, list):
                same &= all(numbers_equal(r[f"{k}[{i}]"], x) for i, x in enumerate(v))
            elif isinstance(v, str):
                same &= r[k] == v
            else:
                same &= numbers_equal(r[k], v)
    check("sweep CSV round-trips to the NDJSON's numbers", same, f"{len(runs)} runs")
    passed = sum(results)
    print(f"formats: {passed} passed, {len(results) - passed} failed", flush=True)
    return 0 if passed == len(results) else 1


if __name__ == "__main__":
    sys.exit(main())

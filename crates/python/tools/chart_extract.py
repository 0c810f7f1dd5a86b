"""Cut a coastline extract for cgtc's charts out of Natural Earth's 1:10m land.

The source is the npm package world-atlas (version 2.0.2, ISC licence for the package; the data
is Natural Earth 4.1.0, public domain): its land-10m.json, TopoJSON quantized to 0.0036° of
longitude by 0.00169° of latitude (about 250 m by 190 m at 50° N). This tool decodes the
topology (arcs delta-encoded on the quantization grid, a negative index ~i for arc i reversed),
takes every land polygon whose box meets the wanted box, intersects it with the box (shapely,
repaired with make_valid where the quantization made it invalid) and writes the pieces as a
GeoJSON FeatureCollection of Polygons, coordinates rounded to 1e-6°.

    npm install world-atlas@2
    python chart_extract.py node_modules/world-atlas/land-10m.json solent \
        --lon -1.75 -0.95 --lat 50.55 50.95 --out scenarios/charts/solent.geojson
"""

import argparse
import json

from shapely.geometry import Polygon, box, mapping
from shapely.validation import make_valid


def decode_arcs(topology):
    sx, sy = topology["transform"]["scale"]
    tx, ty = topology["transform"]["translate"]
    arcs = []
    for arc in topology["arcs"]:
        x = y = 0
        pts = []
        for dx, dy in arc:
            x += dx
            y += dy
            pts.append((x * sx + tx, y * sy + ty))
        arcs.append(pts)
    return arcs


def ring(arcs, indices):
    out = []
    for i in indices:
        pts = arcs[i] if i >= 0 else list(reversed(arcs[~i]))
        # Consecutive arcs share their joining point.
        out.extend(pts if not out else pts[1:])
    return out


def polygons(topology):
    arcs = decode_arcs(topology)
    for geom in topology["objects"]["land"]["geometries"]:
        parts = [geom["arcs"]] if geom["type"] == "Polygon" else geom["arcs"]
        for part in parts:
            rings = [ring(arcs, r) for r in part]
            if len(rings[0]) >= 4:
                yield Polygon(rings[0], [r for r in rings[1:] if len(r) >= 4])


def pieces(geom):
    if geom.is_empty:
        return
    if geom.geom_type == "Polygon":
        yield geom
    elif geom.geom_type in ("MultiPolygon", "GeometryCollection"):
        for g in geom.geoms:
            yield from pieces(g)


def rounded(coords):
    return [[round(x, 6), round(y, 6)] for x, y in coords]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("topology")
    ap.add_argument("name")
    ap.add_argument("--lon", nargs=2, type=float, required=True)
    ap.add_argument("--lat", nargs=2, type=float, required=True)
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    with open(a.topology) as f:
        topology = json.load(f)
    window = box(a.lon[0], a.lat[0], a.lon[1], a.lat[1])
    features = []
    for poly in polygons(topology):
        if not poly.intersects(window):
            continue
        if not poly.is_valid:
            poly = make_valid(poly)
        for piece in pieces(poly.intersection(window)):
            piece = piece.simplify(0)  # drops collinear and repeated vertices only
            if piece.area <= 0:
                continue
            features.append(piece)
    # Largest first: the mainland, then the islands.
    features.sort(key=lambda p: -p.area)
    doc = {
        "type": "FeatureCollection",
        "name": a.name,
        "source": "Natural Earth 4.1.0 1:10m land (public domain), from the npm package world-atlas 2.0.2 (land-10m.json), cut by crates/python/tools/chart_extract.py",
        "bbox": [a.lon[0], a.lat[0], a.lon[1], a.lat[1]],
        "features": [],
    }
    for k, p in enumerate(features):
        geom = mapping(p)
        doc["features"].append(
            {
                "type": "Feature",
                "properties": {"name": f"{a.name}-land-{k}"},
                "geometry": {
                    "type": "Polygon",
                    "coordinates": [rounded(r) for r in geom["coordinates"]],
                },
            }
        )
    with open(a.out, "w") as f:
        json.dump(doc, f, indent=None, separators=(",", ":"))
        f.write("\n")
    n = sum(len(f["geometry"]["coordinates"][0]) for f in doc["features"])
    print(f"{a.out}: {len(features)} polygons, {n} outer vertices")


if __name__ == "__main__":
    main()

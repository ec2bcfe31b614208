"""Exports of a design (rodbench/pipeline/export.py): a 1:1 SVG and a watertight STL tube."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ElementTree
from collections import Counter

import numpy as np
import pytest

from rodbench import cli, read_shape_csv, turning_to_xy, write_shape_csv
from rodbench.model.inextensible import solve_static
from rodbench.pipeline.export import MM_PER_UNIT, TUBE_SIDES, read_stl, svg_text, write_stl

RADIUS = 1e-3
NATURAL = turning_to_xy(0.25 * np.sin(np.linspace(0.0, 4.0, 38)), theta0=0.6, dl=0.01,
                        origin=(0.05, -0.02))


def _edges_per_face_count(triangles: np.ndarray) -> tuple[Counter, Counter]:
    """Undirected and directed edges of a triangle soup, vertices matched exactly."""
    _, index = np.unique(triangles.reshape(-1, 3), axis=0, return_inverse=True)
    faces = index.reshape(-1, 3)
    directed = Counter()
    for a, b, c in faces:
        directed.update([(a, b), (b, c), (c, a)])
    undirected = Counter()
    for (a, b), n in directed.items():
        undirected[min(a, b), max(a, b)] += n
    return undirected, directed


def test_the_stl_tube_is_watertight_and_oriented(tmp_path):
    path = tmp_path / "natural.stl"
    write_stl(path, NATURAL, RADIUS)
    triangles = read_stl(path)
    assert triangles.shape == (2 * TUBE_SIDES * len(NATURAL), 3, 3)
    undirected, directed = _edges_per_face_count(triangles)
    assert set(undirected.values()) == {2}  # every edge shared by exactly two faces
    assert set(directed.values()) == {1}  # and walked once each way: consistent orientation
    assert len(undirected) == 1.5 * len(triangles)  # E = 3F/2 for a closed surface
    corners = triangles.astype(float)
    volume = np.linalg.det(corners).sum() / 6.0  # positive: the faces point outwards
    length = 0.01 * (len(NATURAL) - 1) * MM_PER_UNIT
    polygon = 0.5 * TUBE_SIDES * np.sin(2 * np.pi / TUBE_SIDES) * (RADIUS * MM_PER_UNIT) ** 2
    assert volume == pytest.approx(polygon * length, rel=0.02)


def test_the_stl_centreline_is_the_natural_shape(tmp_path):
    path = tmp_path / "natural.stl"
    write_stl(path, NATURAL, RADIUS)
    vertices = np.unique(read_stl(path).reshape(-1, 3), axis=0).astype(float)
    nodes = NATURAL * MM_PER_UNIT
    r = RADIUS * MM_PER_UNIT
    for node in nodes:  # each node's ring: the vertices one radius from it, centred on it
        ring = vertices[np.abs(np.linalg.norm(vertices - [*node, 0.0], axis=1) - r) < 1e-4]
        assert len(ring) == TUBE_SIDES
        np.testing.assert_allclose(ring.mean(axis=0), [*node, 0.0], rtol=0, atol=1e-4)
    centres = np.column_stack([nodes, np.zeros(len(nodes))])
    on = np.linalg.norm(vertices[:, None] - centres[None], axis=2).min(axis=1) < 1e-4
    ends = vertices[on][np.argsort(vertices[on][:, 0])]
    expected = centres[[0, -1]][np.argsort(centres[[0, -1], 0])]
    np.testing.assert_allclose(ends, expected, rtol=0, atol=1e-4)  # the caps: the end nodes


def test_the_svg_is_the_natural_shape_at_one_to_one_in_mm():
    root = ElementTree.fromstring(svg_text(NATURAL, RADIUS))
    width = float(root.get("width").removesuffix("mm"))
    box = [float(v) for v in root.get("viewBox").split()]
    assert width == pytest.approx(box[2])  # one viewBox unit is one millimetre
    (path,) = [e for e in root.iter() if e.tag.endswith("path")]
    assert float(path.get("stroke-width")) == pytest.approx(2 * RADIUS * MM_PER_UNIT)
    points = np.array(re.findall(r"[ML](-?[\d.]+),(-?[\d.]+)", path.get("d")), dtype=float)
    np.testing.assert_allclose(points * [1, -1], NATURAL * MM_PER_UNIT, atol=1e-4)


def test_design_exports_both(tmp_path, capsys):
    target = tmp_path / "target.csv"
    write_shape_csv(target, solve_static(0.25 * np.sin(np.linspace(0.0, 4.0, 38)),
                                         0.05, 0.6).xy * 0.01)
    svg, stl = tmp_path / "natural.svg", tmp_path / "natural.stl"
    status = cli.main(["design", str(target), "-o", str(tmp_path / "n.csv"),
                       "--youngs-modulus", "1e9", "--radius", "5e-4", "--density", "1000",
                       "--export", str(svg), "--export", str(stl)])
    assert status == 0
    natural = read_shape_csv(tmp_path / "n.csv")
    root = ElementTree.fromstring(svg.read_text())
    (path,) = [e for e in root.iter() if e.tag.endswith("path")]
    assert float(path.get("stroke-width")) == pytest.approx(1.0)
    assert len(read_stl(stl)) == 2 * TUBE_SIDES * len(natural)
    assert cli.main(["design", str(target), "-o", str(tmp_path / "n.csv"),
                     "--dl-over-lgb", "0.05", "--export", str(tmp_path / "n.obj")]) == 2
    assert "write .svg or .stl" in capsys.readouterr().err

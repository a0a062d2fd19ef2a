#!/usr/bin/python3
"""Writes a two-sphere head-on collision scene with h5py, in the layout of
docs/checkpoint-format.md. The spheres approach each other at --speed (each) with their
surfaces 0.2 apart, so they touch at t = 0.1 / speed (t = 1 by default) and separate a few
milliseconds later. Run it through the engine with
    bin/shear --in two_spheres.h5 --out after.h5 --duration 1.5 --series energy.h5
(the scene has no driven group, so shear integrates it as it is; the series holds the kinetic
energy, momentum, angular momentum and contact count every output.series_every).
"""
import argparse

import h5py
import numpy as np

parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
parser.add_argument("--out", default="two_spheres.h5")
parser.add_argument("--speed", type=float, default=0.1, help="approach speed of each sphere")
parser.add_argument("--restitution", type=float, default=0.7)
args = parser.parse_args()

radius, density = 0.5, 1.0
mass = density * 4.0 / 3.0 * np.pi * radius**3
position = np.array([[4.4, 5.0, 5.0], [5.6, 5.0, 5.0]])  # surfaces 0.2 apart
velocity = np.array([[args.speed, 0, 0], [-args.speed, 0, 0]])

with h5py.File(args.out, "w") as f:
    f.create_group("h5md").attrs["version"] = np.array([1, 1], dtype=np.int32)
    f["h5md"].create_group("author").attrs["name"] = "example script"
    f["h5md"].create_group("creator").attrs["name"] = "two_sphere_scene.py"
    f.create_group("h5md/modules/gouge").attrs["version"] = "1"

    particles = f.create_group("particles/all")
    box = particles.create_group("box")
    box.attrs["dimension"] = 3
    box.attrs["boundary"] = np.array([b"none", b"none", b"none"])
    box["edges"] = np.array([10.0, 10.0, 10.0])
    # Time-independent data may be a plain (N, 3) dataset; the engine also reads H5MD
    # {step, time, value} elements.
    particles["position"] = position
    particles["velocity"] = velocity
    particles["radius"] = np.full(2, radius)
    particles["mass"] = np.full(2, mass)
    particles["id"] = np.array([1, 2], dtype=np.int64)

    parameters = f.create_group("parameters")
    parameters.attrs["contact.model"] = "linear"
    parameters.attrs["contact.scale_by_radius"] = "false"
    parameters.attrs["contact.kn"] = "1e5"
    parameters.attrs["contact.kt"] = "0"
    parameters.attrs["contact.mu_static"] = "0"
    parameters.attrs["contact.mu_dynamic"] = "0"
    parameters.attrs["contact.restitution"] = str(args.restitution)
print(f"wrote {args.out}")

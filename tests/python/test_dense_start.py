"""Dense starts beyond the rod packer's reach (scenes.dense_packing): a packing at 0.61 in a
taller box, compressed under shear to the box that holds the target phi."""
import os
import subprocess
import sys

import h5py
import numpy as np
import pytest

import densus
from densus import scenes

ROOT = os.path.join(os.path.dirname(__file__), "..", "..")


def test_rods_compressed_to_the_target_box_stay_rigid():
    pk = scenes.dense_packing(0.65, 0.0, rods=True, box=(8, 16, 8), aspect_ratio=1.5,
                              log_term=False, seed=3)
    assert pk.box.edges[1] == pytest.approx(16.0, rel=1e-12)  # the height asked for
    assert pk.phi == pytest.approx(0.65, abs=0.01)           # a whole number of rods
    assert pk.phi > densus.MAX_ROD_PACKING_PHI
    assert pk.min_gap > -0.1                                  # overlaps stay small
    # The packing builds a scene whose rods are the compressed ones, rigid: members at their
    # body-frame offsets from the centres.
    scene, _, _ = scenes.kolmogorov_scene(phi=0.65, mu_p=0.0, kappa=0.02, box=(8, 16, 8),
                                          rods=True, aspect_ratio=1.5, packing=pk,
                                          log_term=False)
    assert scene.observables().phi == pytest.approx(pk.phi, rel=1e-12)


def test_script_starts_rods_at_065(tmp_path):
    out = str(tmp_path / "r.h5")
    subprocess.run([sys.executable, os.path.join(ROOT, "scripts", "kolmogorov.py"), "--rods",
                    "--aspect-ratio", "1.5", "--phi", "0.65", "--box", "8", "16", "8",
                    "--strain", "0.02", "--no-log-term", "--quiet", "--threads", "1",
                    "--out", out], check=True, capture_output=True, text=True)
    with h5py.File(out, "r") as f:
        assert f["parameters"].attrs["phi"] == pytest.approx(0.65, abs=0.01)
        np.testing.assert_allclose(f["particles/all/box/edges"][...], [8, 16, 8], rtol=1e-12)


def test_spheres_beyond_the_packer_are_refused():
    with pytest.raises(ValueError, match="phi = 0.66 is invalid"):
        scenes.dense_packing(0.66, 0.2, rods=False, n=100)
    with pytest.raises(ValueError, match="phi = 0.75 is invalid"):
        scenes.dense_packing(0.75, 0.0, rods=True, n=100)

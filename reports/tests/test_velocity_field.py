"""The thesis case's velocity-field CSV: both accepted layouts (explicit w, or
sphv project's gradq from which w = v + ∇q), the divergence numbers, and
malformed files refused with the file and row named."""
import math
import os
import shutil
import sys
import tempfile
import unittest

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from sphv_reports import velocity_field  # noqa: E402
from sphv_reports.errors import InputError  # noqa: E402


class VelocityField(unittest.TestCase):
    def setUp(self):
        self.tmp = tempfile.mkdtemp(prefix="sphv-velocity-")

    def tearDown(self):
        shutil.rmtree(self.tmp)

    def write(self, text):
        path = os.path.join(self.tmp, "field.csv")
        with open(path, "w") as f:
            f.write(text)
        return path

    def test_before_is_reconstructed_from_gradq_as_sphv_project_writes_it(self):
        path = self.write("# sphv project output\nx,y,q,gradq_x,gradq_y,v_x,v_y,div_before,div_after\n"
                          "0.1,0.2,0,0.25,-0.5,0.25,0.5,3,-4\n0.3,0.2,0,1,2,-1,-2,0,0\n")
        data = velocity_field.load(path)
        self.assertEqual(data["before"], [(0.5, 0.0), (0.0, 0.0)])
        self.assertEqual(data["after"], [(0.25, 0.5), (-1.0, -2.0)])
        self.assertTrue(data["before_from_gradq"])
        self.assertFalse(data["has_kind"])
        numbers = velocity_field.summary(data)
        self.assertEqual(numbers["div_before"], (3.0, math.sqrt(9 / 2)))
        self.assertEqual(numbers["div_after"], (4.0, math.sqrt(16 / 2)))

    def test_explicit_before_and_kind(self):
        path = self.write("x,y,kind,w_x,w_y,v_x,v_y,div_before,div_after\n"
                          "0.1,0.1,fluid,0.5,0,0.4,0.1,2,1\n-0.1,0.1,boundary,0,0,0,0,50,50\n")
        data = velocity_field.load(path)
        self.assertEqual(data["fluid"], [True, False])
        self.assertEqual(data["before"][0], (0.5, 0.0))
        # The summary is over fluid particles only: the boundary's 50 does not count.
        self.assertEqual(velocity_field.summary(data)["div_before"], (2.0, 2.0))

    def test_one_after_per_laplacian(self):
        # The layout of verification/crosscheck/projection_thesis_field.py.
        path = self.write("x,y,kind,u_before,v_before,u_after_difference,v_after_difference,div_before,"
                          "div_after_difference,u_after_brookshaw,v_after_brookshaw,div_after_brookshaw\n"
                          "0.1,0.1,fluid,0.5,0,0.4,0.1,2,1,0.3,0.2,0.5\n")
        self.assertEqual(velocity_field.variants(path), ["difference", "brookshaw"])
        d = velocity_field.load(path, "brookshaw")
        self.assertEqual((d["before"], d["after"], d["div_after"]), ([(0.5, 0.0)], [(0.3, 0.2)], [0.5]))
        d = velocity_field.load(path, "difference")
        self.assertEqual((d["after"], d["div_after"]), ([(0.4, 0.1)], [1.0]))
        self.assertEqual(velocity_field.variants(self.write("x,y,u,v,v_x,v_y\n0,0,1,1,1,1\n")), [None])

    def test_figures_are_png(self):
        path = self.write("x,y,w_x,w_y,v_x,v_y,div_before,div_after\n"
                          + "".join(f"{i / 4},{j / 4},{0.5 if i == j else 0},0,0.1,0.2,{i - j},0.01\n"
                                    for i in range(4) for j in range(4)))
        data = velocity_field.load(path)
        out = os.path.join(self.tmp, "q.png")
        velocity_field.quiver_figure(data, out)
        self.assertTrue(velocity_field.divergence_figure(data, os.path.join(self.tmp, "d.png")))
        with open(out, "rb") as f:
            self.assertEqual(f.read(4), b"\x89PNG")

    def test_missing_columns_and_bad_numbers_are_refused(self):
        with self.assertRaisesRegex(InputError, "needs x, y, the velocity after"):
            velocity_field.load(self.write("x,y,v_x,v_y\n0,0,1,1\n"))
        with self.assertRaisesRegex(InputError, "row 3: a position or velocity is not a number"):
            velocity_field.load(self.write("x,y,u,v,v_x,v_y\n0,0,1,1,1,1\n0,1,a,1,1,1\n"))
        with self.assertRaisesRegex(InputError, "not finite"):
            velocity_field.load(self.write("x,y,u,v,v_x,v_y\n0,0,nan,1,1,1\n"))
        with self.assertRaisesRegex(InputError, "no particles"):
            velocity_field.load(self.write("x,y,u,v,v_x,v_y\n"))


if __name__ == "__main__":
    unittest.main()

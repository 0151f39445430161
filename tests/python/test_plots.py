#!/usr/bin/python3
"""client/python/plot_experiment.py on made-up results shaped like result.json: the
contour panel draws the tracker solid (labelled) and ground truth dotted, table1 shows
every case and compares RMS per case with the paper's, the tau-sweep's reference lines
take their series' colours. No daemon; Debian's python3 with python3-matplotlib."""
import csv
import os
import sys
import unittest

SRC = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
sys.path.insert(0, os.path.join(SRC, "client", "python"))
import plot_experiment  # noqa: E402
from plot_experiment import plt  # noqa: E402
import scratch  # noqa: E402
from scratch import scratch_dir  # noqa: E402


def write_csv(path, columns):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for i in range(5):
            w.writerow([0.1 * i + k for k in range(len(columns))])


def circle_result(tmp, controllers, paper):
    cases = []
    for i, (controller, payload) in enumerate(controllers):
        files = os.path.join(tmp, f"case{i}")
        write_csv(files + "-contour.csv", ["time_s", "x_mm", "y_mm", "z_mm", "contour_error_mm"])
        write_csv(files + "-tracker-contour.csv", ["time_s", "contour_error_mm"])
        cases.append({"controller": controller, "payload_kg": payload, "files": files,
                      "contour_error_mm": {"rms": 3.0 + i, "peak": 4.0 + i},
                      "tracker_contour_error_mm": {"rms": 0.5 + i, "peak": 1.5 + i}})
    rows = [{"controller": c, "payload_kg": m, "contour_error_mm": {"rms": 0.6 + m}}
            for c in paper for m in (0.0, 2.2)]
    return {"cases": cases, "paper": rows}


def contour_axes():
    return plt.gcf().axes[2]


class Plots(unittest.TestCase):
    def setUp(self):
        self.tmp = scratch_dir("hil-test-plots-")
        plt.close("all")

    def test_the_tracker_is_drawn_solid_and_labelled_ground_truth_dotted_in_its_colour(self):
        result = circle_result(self.tmp, [("dob-dpf", 0.0), ("dob-dpf", 2.2)], ["dob-dpf"])
        plot_experiment.PLOTS["circle"](result, os.path.join(self.tmp, "circle.png"))
        lines = contour_axes().get_lines()
        solid = [ln for ln in lines if ln.get_linestyle() == "-"]
        dotted = [ln for ln in lines if ln.get_linestyle() == ":"]
        self.assertEqual((len(solid), len(dotted)), (2, 2))
        self.assertEqual([ln.get_color() for ln in solid], [ln.get_color() for ln in dotted])
        labels = [t.get_text() for t in contour_axes().get_legend().get_texts()]
        self.assertEqual(labels, ["dob-dpf, 0.0 kg", "dob-dpf, 2.2 kg"])
        self.assertIn("tracker (solid)", contour_axes().get_title())

    def test_table1_shows_every_case_and_circle_only_the_papers_controllers(self):
        controllers = [(c, m) for c in ("conventional", "dob", "dob-dpf", "semi-closed")
                       for m in (0.0, 2.2)]
        result = circle_result(self.tmp, controllers, ["conventional", "dob-dpf"])
        plot_experiment.PLOTS["table1"](result, os.path.join(self.tmp, "table1.png"))
        self.assertEqual(len(contour_axes().get_lines()), 2 * 4)  # the paper's controllers
        bars = plt.gcf().axes[3]
        self.assertEqual(len(bars.patches), 8)  # every case, the reference rows apart
        heights = sorted(round(p.get_height(), 6) for p in bars.patches)
        self.assertEqual(heights, [0.5 + i for i in range(8)])  # the tracker's RMS
        self.assertEqual(len([ln for ln in bars.get_lines() if ln.get_marker() == "_"]), 4)
        plt.close("all")
        plot_experiment.PLOTS["circle"](result, os.path.join(self.tmp, "circle.png"))
        self.assertEqual(len(contour_axes().get_lines()), 2 * 4)

    def test_the_tau_sweeps_reference_lines_take_their_series_colours(self):
        points = [{"tau_s": t, "peak_error_mm": t, "peak_accel_band_m_s2": t}
                  for t in (0.01, 0.1, 1.0)]
        result = {"accel_band_hz": 10, "series": [
            {"disturbance": d, "points": points, "reference": {"peak_error_mm": r}}
            for d, r in (("payload", 0.5), ("force", 0.8))]}
        plot_experiment.PLOTS["tau-sweep"](result, os.path.join(self.tmp, "tau.png"))
        lines = plt.gcf().axes[0].get_lines()
        references = [ln for ln in lines if ln.get_linestyle() == ":"]
        series = [ln for ln in lines if ln.get_linestyle() != ":"]
        self.assertEqual(len(references), 2)
        self.assertNotEqual(references[0].get_color(), references[1].get_color())
        self.assertEqual([r.get_color() for r in references], [s.get_color() for s in series])
        labels = [t.get_text() for t in plt.gcf().axes[0].get_legend().get_texts()]
        self.assertIn("force, semi-closed loop", labels)


if __name__ == "__main__":
    scratch.main()

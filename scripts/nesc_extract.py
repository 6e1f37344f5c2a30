#!/usr/bin/env python3
"""Development script (not run by the build or the tests): copy the reference samples of
the NASA NESC atmospheric check-cases that `flightmech verify` compares with into
tests/fixtures/nesc/atmos_NN_samples.csv.

Input: the check-case time histories Atmos_NN_sim_MM.csv of NASA/TM-2015-218675 (Murri,
Jackson & Shelton, "Check-Cases for Verification of 6-Degree-of-Freedom Flight Vehicle
Simulations", NASA NESC, 2015), as published on nescacademy.nasa.gov/flightsim and copied
in nasa/simupy-flight, NESC_data/Atmospheric_checkcases/Atmos_NN_*/. Every simulation tool
(sim_MM) of a case is kept; the samples every 1 s from 0 to 30 s (rows 0, 10, …, 300 of the
0.1 s files); the columns below, values copied verbatim as printed (an empty cell where a
tool does not print the quantity).

Usage: scripts/nesc_extract.py DIR_WITH_ATMOS_CSVS
"""
import csv
import glob
import os
import sys

COLUMNS = [
    "time",
    "altitudeMsl_ft",
    "latitude_deg",
    "longitude_deg",
    "feVelocity_ft_s_X",
    "feVelocity_ft_s_Y",
    "feVelocity_ft_s_Z",
    "eulerAngle_deg_Yaw",
    "eulerAngle_deg_Pitch",
    "eulerAngle_deg_Roll",
    "bodyAngularRateWrtEi_deg_s_Roll",
    "bodyAngularRateWrtEi_deg_s_Pitch",
    "bodyAngularRateWrtEi_deg_s_Yaw",
    "airDensity_slug_ft3",
    "ambientPressure_lbf_ft2",
    "ambientTemperature_dgR",
    "speedOfSound_ft_s",
    "mach",
    "dynamicPressure_lbf_ft2",
    "trueAirspeed_nmi_h",
]
CASES = ["01", "03", "04", "05", "06", "09", "10"]


def main(src):
    out_dir = os.path.join(os.path.dirname(__file__), "..", "tests", "fixtures", "nesc")
    for case in CASES:
        rows = []
        for path in sorted(glob.glob(os.path.join(src, f"Atmos_{case}_sim_*.csv"))):
            sim = os.path.basename(path)[-6:-4]
            with open(path, newline="") as f:
                data = list(csv.DictReader(f))
            if len(data) < 301:
                raise SystemExit(f"{path}: {len(data)} rows, expected 301 (0.1 s, 0-30 s)")
            for i in range(0, 301, 10):
                rows.append([sim] + [data[i].get(c, "").strip() for c in COLUMNS])
        target = os.path.join(out_dir, f"atmos_{case}_samples.csv")
        with open(target, "w", newline="") as f:
            w = csv.writer(f, lineterminator="\n")
            w.writerow(["sim"] + COLUMNS)
            w.writerows(rows)
        print(f"{target}: {len(rows)} rows")


if __name__ == "__main__":
    if len(sys.argv) != 2:
        raise SystemExit(__doc__)
    main(sys.argv[1])

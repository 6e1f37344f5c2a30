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
tool does not print the quantity). The F-16 flights (cases 11 and 12, 180 s) are sampled
every 5 s from 0 to 180 s (rows 0, 50, …, 1800); the tools' files run to 180 s or beyond.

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
# case: (last time s, sampling interval s); the files are at 0.1 s
CASES = {
    "01": (30, 1), "03": (30, 1), "04": (30, 1), "05": (30, 1), "06": (30, 1),
    "07": (30, 1), "08": (30, 1), "09": (30, 1), "10": (30, 1),
    "11": (180, 5), "12": (180, 5),
}


def main(src):
    out_dir = os.path.join(os.path.dirname(__file__), "..", "tests", "fixtures", "nesc")
    for case, (t_end, every) in CASES.items():
        n, step = 10 * t_end + 1, 10 * every
        rows = []
        for path in sorted(glob.glob(os.path.join(src, f"Atmos_{case}_sim_*.csv"))):
            sim = os.path.basename(path)[-6:-4]
            with open(path, newline="") as f:
                data = list(csv.DictReader(f))
            if len(data) < n:
                raise SystemExit(f"{path}: {len(data)} rows, expected {n} (0.1 s, 0-{t_end} s)")
            for i in range(0, n, step):
                if abs(float(data[i]["time"]) - i / 10) > 1e-6:
                    raise SystemExit(f"{path} row {i}: time {data[i]['time']}, expected {i / 10}")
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

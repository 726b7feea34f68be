#!/usr/bin/python3
"""Check one TORCS recording (tools/torcs/record.sh) before it joins the corpus.

    usage: check-torcs-log.py LOG.csv LAPS DECIMATION

Prints "SAMPLES DURATION_S LAPS MAX_SPEED_M_S" and exits 0 when the log is whole: the recorder's
header, every value finite, time never going back and stepping by DECIMATION physics steps
(2 ms each) after the settling samples stamped t = 0, the car moving, and at least LAPS laps
driven. A lap is counted each time the car comes back within 30 m of where it stood on the grid
after having been more than 200 m away (half its farthest distance from there on a small track):
the grid is 25 m before the start line, so a whole lap passes it once. Exits 1 with the reason on standard error otherwise.
"""
import math
import sys

HEADER = "t,x,y,z,roll,pitch,yaw,vx,vy,vz,p,q,r,ax,ay,az,pdot,qdot,rdot"
PHYSICS_STEP_S = 0.002
NEAR_GRID_M, AWAY_M = 30.0, 200.0


def fail(why):
    print(f"{sys.argv[1]}: {why}", file=sys.stderr)
    sys.exit(1)


def main():
    if len(sys.argv) != 4:
        print(__doc__.strip().splitlines()[2].strip(), file=sys.stderr)
        sys.exit(2)
    path, laps_wanted, decimation = sys.argv[1], int(sys.argv[2]), int(sys.argv[3])
    dt = decimation * PHYSICS_STEP_S
    with open(path) as f:
        header = f.readline().strip()
        if header != HEADER:
            fail(f"header is {header!r}, not the recorder's")
        rows = []
        for n, line in enumerate(f, start=2):
            values = [float(v) for v in line.split(",")]
            if len(values) != 19:
                fail(f"line {n} has {len(values)} values, not 19")
            if not all(math.isfinite(v) for v in values):
                fail(f"line {n} has a value that is not finite")
            rows.append(values)
    if len(rows) < 100:
        fail(f"only {len(rows)} samples")
    t = [r[0] for r in rows]
    for n in range(1, len(t)):
        step = t[n] - t[n - 1]
        if step < 0:
            fail(f"time goes back at sample {n}")
        if t[n - 1] > 0 and abs(step - dt) > 1.5e-3:
            fail(f"time steps by {step:.4f} s at sample {n}, not {dt:.3f} s")
    x0, y0 = rows[0][1], rows[0][2]
    distance = [math.hypot(r[1] - x0, r[2] - y0) for r in rows]
    away_m = min(AWAY_M, 0.5 * max(distance))
    laps, away = 0, False
    for d in distance:
        if d > away_m:
            away = True
        elif away and d < NEAR_GRID_M:
            laps, away = laps + 1, False
    speed = max(math.hypot(r[7], r[8]) for r in rows)
    duration = t[-1] - t[0]
    print(f"{len(rows)} {duration:.2f} {laps} {speed:.1f}")
    if speed < 10:
        fail(f"the car barely moved (top speed {speed:.1f} m/s)")
    if laps < laps_wanted:
        fail(f"{laps} laps driven, not {laps_wanted} (the robot left the track or stopped)")


if __name__ == "__main__":
    main()

"""Writes an SP3-c file (test fixture) from `canyon sky --format csv` outputs: usage
sky_to_sp3.py IN OUT [--predicted]. IN holds blocks "# YYYY-MM-DDTHH:MM:SS" (GPST) each followed
by the sky CSV at that instant; GPS satellites only. --predicted flags every position as
predicted (orbit prediction flag 'P' in column 80), as an ultra-rapid file's second half.
Positions in km (F14.6), clocks in microseconds (F14.6), per the SP3-c format.
"""
import sys

src, dst = sys.argv[1], sys.argv[2]
predicted = "--predicted" in sys.argv[3:]
epochs, sats = [], set()
for line in open(src):
    line = line.rstrip("\n")
    if line.startswith("# "):
        epochs.append((line[2:], []))
    elif line.startswith("G") and epochs:
        f = line.split(",")
        epochs[-1][1].append(f)
        sats.add(f[0])
sats = sorted(sats)
t0 = epochs[0][0]
y, mo, d = int(t0[0:4]), int(t0[5:7]), int(t0[8:10])
out = [f"#cP{y:4d} {mo:2d} {d:2d}  0  0  0.00000000 {len(epochs):7d} ORBIT IGS14 FIT  TST",
       "## 2399 172800.00000000   900.00000000 61158 0.0000000000000"]
ids = "".join(sats) + "  0" * (17 * 5 - len(sats))
for k in range(5):
    out.append(("+  %3d   " % len(sats) if k == 0 else "+        ") + ids[51 * k:51 * (k + 1)])
for k in range(5):
    out.append("++       " + "  0" * 17)
out += ["%c G  cc GPS ccc cccc cccc cccc cccc ccccc ccccc ccccc ccccc",
        "%c cc cc ccc ccc cccc cccc cccc cccc ccccc ccccc ccccc ccccc",
        "%f  1.2500000  1.025000000  0.00000000000  0.000000000000000",
        "%f  0.0000000  0.000000000  0.00000000000  0.000000000000000",
        "%i    0    0    0    0      0      0      0      0         0",
        "%i    0    0    0    0      0      0      0      0         0",
        "/* canyon test fixture: broadcast orbits written as SP3"]
for t, rows in epochs:
    out.append(f"*  {t[0:4]} {int(t[5:7]):2d} {int(t[8:10]):2d} {int(t[11:13]):2d} "
               f"{int(t[14:16]):2d} {float(t[17:19]):11.8f}")
    for f in rows:
        x, yy, z = (float(v) / 1000.0 for v in f[2:5])
        clock = float(f[5]) * 1e6 if f[5] else 999999.999999
        line = f"P{f[0]}{x:14.6f}{yy:14.6f}{z:14.6f}{clock:14.6f}"
        if predicted:
            line = line.ljust(79) + "P"
        out.append(line)
out.append("EOF")
open(dst, "w").write("\n".join(out) + "\n")

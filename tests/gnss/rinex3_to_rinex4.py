"""Rewrites a RINEX 3.0x navigation file as RINEX 4.00 (test fixture; RINEX 4.00 section 5.4 and
appendix tables A5-A37): usage rinex3_to_rinex4.py IN[.gz] OUT [--extras]

- header: version line "4.00 N: GNSS NAV DATA M: ..."; the IONOSPHERIC CORR and TIME SYSTEM
  CORR lines (gone from RINEX 4 headers) become ION and STO records at the top of the data;
- every record gets its "> EPH <sv> <message>" line: GPS/QZSS/NavIC LNAV, Galileo INAV or FNAV
  (data-source bit 1 = F/NAV E5a), BeiDou D1 (MEO/IGSO) or D2 (GEO: PRN 1-5, 59-63), GLONASS
  FDMA (plus the fourth broadcast-orbit line RINEX 4 adds: status flags, L1/L2 group delay
  difference, URAI, health flags, written as zeros), SBAS;
- with --extras, records canyon reads without computing: a GPS CNAV (9 lines), a GPS CNV2 (10
  lines), a BeiDou CNV1 (10 lines) and an EOP record.
The legacy records' own lines are copied unchanged, so their orbits must come out identical.
"""
import gzip
import sys

src, dst = sys.argv[1], sys.argv[2]
extras = "--extras" in sys.argv[3:]
opener = gzip.open if src.endswith(".gz") else open
lines = opener(src, "rt").read().splitlines()
end = next(i for i, l in enumerate(lines) if l[60:].strip() == "END OF HEADER")
header, body = lines[:end + 1], lines[end + 1:]

version = header[0]
system = version[40] if len(version) > 40 else "M"
names = {"M": "M: MIXED", "G": "G: GPS", "R": "R: GLONASS", "E": "E: GALILEO", "C": "C: BEIDOU",
         "J": "J: QZSS", "I": "I: NAVIC/IRNSS", "S": "S: SBAS"}
out = [f"{4.00:9.2f}" + " " * 11 + "N: GNSS NAV DATA".ljust(20) + names.get(system, system).ljust(20)
       + "RINEX VERSION / TYPE"]
records = []
ion, sto = {}, []
for l in header[1:]:
    label = l[60:].strip()
    if label == "IONOSPHERIC CORR":
        ion[l[:4].strip()] = l[5:60].split()
    elif label == "TIME SYSTEM CORR":
        sto.append(l)
    else:
        out.append(l)
epoch = None
for l in body:
    if l[:1].isalpha():
        epoch = l[3:23]
        break

def d19(v):
    return f"{float(v):19.12E}".replace("E", "e")

# STO: one per TIME SYSTEM CORR line (A0, A1, T, W).
for l in sto:
    code, a0, a1, t, w = l[:4], l[5:22], l[22:38], l[38:45], l[45:50]
    sv = {"GP": "G01", "GA": "E01", "GL": "R01", "IR": "I01", "BD": "C01", "QZ": "J01"}.get(code[:2], "G01")
    records.append([f"> STO {sv} LNAV", f"    {epoch}    {code:<18}{'':<18}{'':<18}",
                    "    " + d19(float(t)) + d19(a0.replace("D", "e")) + d19(a1.replace("D", "e")) + d19(0)])
# ION: Klobuchar alpha/beta pairs.
for key, sv in (("GPS", "G01"), ("QZS", "J01"), ("BDS", "C01"), ("IRN", "I01")):
    a, b = ion.get(key + "A"), ion.get(key + "B")
    if a and b:
        records.append([f"> ION {sv} LNAV", f"    {epoch}" + "".join(d19(v) for v in a[:3]),
                        "    " + "".join(d19(v) for v in [a[3]] + b[:3]),
                        "    " + d19(b[3]) + d19(1)])
if "GAL" in ion:
    g = ion["GAL"]
    records.append(["> ION E01 IFNV", f"    {epoch}" + "".join(d19(v) for v in g[:3]), "    " + d19(0)])

def message(sv, rec):
    s, prn = sv[0], int(sv[1:])
    if s in "GJI":
        return "LNAV"
    if s == "E":
        source = int(float(rec[5][23:42].replace("D", "e")))
        return "FNAV" if source & 2 else "INAV"
    if s == "C":
        return "D2" if prn <= 5 or prn >= 59 else "D1"
    if s == "R":
        return "FDMA"
    return "SBAS"

i = 0
first_gps = None
while i < len(body):
    l = body[i]
    if not l.strip():
        i += 1
        continue
    sv = l[:3]
    n = 4 if sv[0] in "RS" else 8
    rec = body[i:i + n]
    i += n
    if sv[0] == "R":
        rec = rec + ["    " + d19(0) * 4]
    records.append([f"> EPH {sv} {message(sv, rec)}"] + rec)
    if sv[0] == "G" and first_gps is None:
        first_gps = rec

if extras and first_gps:
    sv = first_gps[0][:3]
    zeros = "    " + d19(0) * 4
    records.append([f"> EPH {sv} CNAV", first_gps[0]] + [zeros] * 8)
    records.append([f"> EPH {sv} CNV2", first_gps[0]] + [zeros] * 9)
    records.append(["> EPH C19 CNV1", "C19 " + epoch + d19(0) * 3] + [zeros] * 9)
    records.append(["> EOP G01 CNVX", f"    {epoch}" + d19(0) * 3, zeros, zeros])

with open(dst, "w") as f:
    f.write("\n".join(out) + "\n")
    for r in records:
        f.write("\n".join(r) + "\n")

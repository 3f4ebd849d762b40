"""Rewrites a RINEX 3.0x navigation file as RINEX 4.00 (test fixture; RINEX 4.00 section 5.4 and
appendix tables A5-A37): usage rinex3_to_rinex4.py IN[.gz] OUT [--civil] [--extras]

- header: version line "4.00 N: GNSS NAV DATA M: ..."; the IONOSPHERIC CORR and TIME SYSTEM
  CORR lines (gone from RINEX 4 headers) become ION and STO records at the top of the data;
- every record gets its "> EPH <sv> <message>" line: GPS/QZSS/NavIC LNAV, Galileo INAV or FNAV
  (data-source bit 1 = F/NAV E5a), BeiDou D1 (MEO/IGSO) or D2 (GEO: PRN 1-5, 59-63), GLONASS
  FDMA (plus the fourth broadcast-orbit line RINEX 4 adds: status flags, L1/L2 group delay
  difference, URAI, health flags, written as zeros), SBAS;
- with --civil, every GPS and QZSS record whose toe equals its toc is written as a civil
  message instead (even PRNs CNAV, 9 lines; odd PRNs CNV2, 10 lines), and every BeiDou MEO/IGSO
  D1 record whose toe equals its toc as CNV1, CNV2 or CNV3 (PRN mod 3; 10, 10 and 9 lines), in
  the RINEX 4.00 civil layouts (tables A8-A9, A13-A14, A17-A19): ADOT and Delta n0 dot 0,
  health and group delay moved to their fields, the rest zero. With ADOT = Delta n0 dot = 0 and
  toe = toc the civil orbit equations are the legacy ones, so the sky must not change;
- with --extras, records canyon reads without computing: a NavIC L1NV, a BeiDou CNV1 of a GEO
  satellite and an EOP record.
The legacy records' own lines are copied unchanged, so their orbits must come out identical.
"""
import gzip
import sys

src, dst = sys.argv[1], sys.argv[2]
extras = "--extras" in sys.argv[3:]
civil = "--civil" in sys.argv[3:]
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

def field(line, k):
    """Field k (0-3) of a continuation line, as a float (blank = 0)."""
    text = line[4 + 19 * k:4 + 19 * (k + 1)].strip().replace("D", "e")
    return float(text) if text else 0.0

def orbit(*values):
    return "    " + "".join(d19(v) for v in values)

def seconds_of_week(epoch_line):
    import datetime
    y, mo, d, h, mi, se = (int(x) for x in epoch_line[3:23].split())
    day = datetime.date(y, mo, d)
    return ((day.weekday() + 1) % 7) * 86400 + h * 3600 + mi * 60 + se

def civil_record(sv, rec):
    """The civil-message rewrite of a legacy GPS/QZSS LNAV or BeiDou D1 record, or None."""
    s, prn = sv[0], int(sv[1:])
    if field(rec[3], 0) != seconds_of_week(rec[0]):  # toe must equal toc
        return None
    o = [[field(l, k) for k in range(4)] for l in rec[1:8]]
    head = [orbit(0.0, *o[0][1:]), rec[2], rec[3], rec[4]]
    if s in "GJ":
        health, tgd, t_tm = o[5][1], o[5][2], o[6][0]
        if s == "J":
            # QZSS LNAV health is a 6-bit word (L1 C/A flags 0x30); CNAV's is the L1/L2/L5
            # flags: a record usable on L1 C/A becomes all-healthy, any other unhealthy.
            health = 0.0 if (int(health) & 0x30) == 0 else 1.0
        message = "CNAV" if prn % 2 == 0 else "CNV2"
        lines = head + [orbit(o[4][0], 0.0, 0.0, 0.0), orbit(0.0, health, tgd, 0.0),
                        orbit(0.0, 0.0, 0.0, 0.0)]
        if message == "CNV2":
            lines.append(orbit(0.0, 0.0))
        lines.append(orbit(t_tm, o[4][2]))
        return message, [rec[0]] + lines
    if s == "C" and not (prn <= 5 or prn >= 59):
        health, tgd1, t_tm, iode = o[5][1], o[5][2], o[6][0], o[0][0]
        message = ("CNV1", "CNV2", "CNV3")[prn % 3]
        lines = head + [orbit(o[4][0], 0.0, 3.0, 0.0), orbit(0.0, 0.0, 0.0, 0.0)]
        if message == "CNV3":
            lines += [orbit(0.0, health, 0.0, tgd1), orbit(t_tm)]
        else:
            lines += [orbit(0.0, 0.0, tgd1 if message == "CNV1" else 0.0,
                            tgd1 if message == "CNV2" else 0.0),
                      orbit(0.0, health, 0.0, 0.0), orbit(t_tm, 0.0, 0.0, iode)]
        return message, [rec[0]] + lines
    return None

i = 0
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
    converted = civil_record(sv, rec) if civil and sv[0] in "GJC" else None
    if converted:
        records.append([f"> EPH {sv} {converted[0]}"] + converted[1])
    else:
        records.append([f"> EPH {sv} {message(sv, rec)}"] + rec)

if extras:
    zeros = "    " + d19(0) * 4
    records.append(["> EPH I02 L1NV", "I02" + epoch + d19(0) * 3] + [zeros] * 9)
    records.append(["> EPH C01 CNV1", "C01" + epoch + d19(0) * 3] +
                   [zeros, zeros, zeros, zeros, orbit(0, 0, 1, 0)]
                   + [zeros] * 4)
    records.append(["> EOP G01 CNVX", f"    {epoch}" + d19(0) * 3, zeros, zeros])

with open(dst, "w") as f:
    f.write("\n".join(out) + "\n")
    for r in records:
        f.write("\n".join(r) + "\n")

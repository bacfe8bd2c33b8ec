#!/usr/bin/env python3
"""Writes the newer OpenFOAM layouts of the first 10 rows (0.05-0.5 s) of the v1912 run in
v1912/postProcessing/*/0, laid out character for character as the newer sources write them
(see README.md for the source files and commits), so that the tests can check that the same
run reads to the same numbers whichever layout it comes in. Width 16 = writePrecision 8 +
writeFile::addChars 8, as in the v1912 run (controlDict writePrecision 8)."""
import os
import re

HERE = os.path.dirname(os.path.abspath(__file__))
W = 16
ROWS = 10


def rows(path):
    """(time name, [numbers]) of each data row, parentheses dropped."""
    out = []
    for line in open(path):
        if line.startswith('#') or not line.strip():
            continue
        tok = line.replace('(', ' ').replace(')', ' ').split()
        out.append((tok[0], tok[1:]))
    return out[:ROWS]


def header_values(path):
    """'# key : value' lines of a v1912 header, as (key, value)."""
    out = []
    for line in open(path):
        m = re.match(r'# (\S+)\s+: (.*)$', line)
        if m:
            out.append((m.group(1), m.group(2)))
    return out


def commented(s):  # writeFile::writeCommented / writeHeader (left-justified, width W - 2)
    return '# ' + s.ljust(W - 2)


def header_value(k, v):  # writeFile::writeHeaderValue
    return '# ' + k.ljust(W - 2) + ': ' + v


def write(path, lines):
    os.makedirs(os.path.dirname(path), exist_ok=True)
    with open(path, 'w') as f:
        f.write('\n'.join(lines) + '\n')


v1912 = os.path.join(HERE, 'v1912', 'postProcessing')
force = rows(os.path.join(v1912, 'forces', '0', 'force.dat'))
moment = rows(os.path.join(v1912, 'forces', '0', 'moment.dat'))
coeff = rows(os.path.join(v1912, 'forceCoeffs', '0', 'coefficient.dat'))
coeff_names = open(os.path.join(v1912, 'forceCoeffs', '0', 'coefficient.dat')).read()
coeff_names = [l for l in coeff_names.splitlines() if l.startswith('# Time')][0].split()[2:]
cofr = dict(header_values(os.path.join(v1912, 'forces', '0', 'force.dat')))['CofR']
fc_values = dict(header_values(os.path.join(v1912, 'forceCoeffs', '0', 'coefficient.dat')))

# openfoam.com v2206+: forces::writeIntegratedDataFileHeader / writeIntegratedDataFile
# (writeValue: ' ' before each component, no width), forceCoeffs with `coefficients (Cd Cl
# CmPitch);` written in sorted order with a tab before each value.
com = os.path.join(HERE, 'v2206', 'postProcessing')
lines = [commented('Force'), header_value('CofR', cofr), '#',
         commented('Time') + '\t' + 'total_x total_y total_z'.ljust(W) + '\t' +
         'pressure_x pressure_y pressure_z'.ljust(W) + '\t' + 'viscous_x viscous_y viscous_z'.ljust(W)]
lines += [t.ljust(W) + ''.join(' ' + v for v in vals) for t, vals in force]
write(os.path.join(com, 'forces', '0', 'force.dat'), lines)
picked = ['Cd', 'Cl', 'CmPitch']
lines = [commented('Force and moment coefficients')]
lines += [header_value(k, fc_values[k]) for k in
          ['dragDir', 'sideDir', 'liftDir', 'rollAxis', 'pitchAxis', 'yawAxis', 'magUInf', 'lRef', 'Aref', 'CofR']]
lines += ['#', commented('Time') + ''.join('\t' + n.ljust(W) for n in picked)]
lines += [t.ljust(W) + ''.join('\t' + vals[coeff_names.index(n)] for n in picked) for t, vals in coeff]
write(os.path.join(com, 'forceCoeffs', '0', 'coefficient.dat'), lines)

# OpenFOAM.org 11-13: forcesBase::writeFileHeader / writeForces without porosity (pressure and
# viscous vectors of the force, then of the moment), forceCoeffs::writeFileHeader / execute
# (Cm Cd Cl Cl(f) Cl(r)) with liftDir (0 1 0), dragDir (1 0 0), pitchAxis (0 0 1), magUInf 1,
# lRef 1, Aref 1, rhoInf 1.2: the coefficients from the v1912 totals, Cl(f) = Cl/2 + Cm.
org = os.path.join(HERE, 'org11', 'postProcessing')
vec = lambda v: '(' + ' '.join(v) + ')'
lines = [commented('Forces'), header_value('CofR', cofr),
         commented('Time') + 'forces(pressure viscous)\tmoments(pressure viscous)']
for (t, f), (_, m) in zip(force, moment):
    lines.append(t.ljust(W) + '\t(' + vec(f[3:6]) + ' ' + vec(f[6:9]) + ') (' + vec(m[3:6]) + ' ' + vec(m[6:9]) + ')')
write(os.path.join(org, 'forces', '0', 'forces.dat'), lines)
e = lambda x: '%.8e' % x
lines = [commented('Force coefficients'), header_value('liftDir', vec([e(0), e(1), e(0)])),
         header_value('dragDir', vec([e(1), e(0), e(0)])), header_value('pitchAxis', vec([e(0), e(0), e(1)])),
         header_value('magUInf', e(1)), header_value('lRef', e(1)), header_value('Aref', e(1)),
         header_value('CofR', cofr),
         commented('Time') + ''.join('\t' + n.ljust(W) for n in ['Cm', 'Cd', 'Cl', 'Cl(f)', 'Cl(r)'])]
q = 0.5 * 1.2 * 1.0 ** 2 * 1.0
for (t, f), (_, m) in zip(force, moment):
    cd, cl, cm = float(f[0]) / q, float(f[1]) / q, float(m[2]) / q
    lines.append(t.ljust(W) + ''.join('\t' + e(x) for x in [cm, cd, cl, cl / 2 + cm, cl / 2 - cm]))
write(os.path.join(org, 'forceCoeffs', '0', 'forceCoeffs.dat'), lines)

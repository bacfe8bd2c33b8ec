#!/usr/bin/env python3
"""Lists paths named in the study READMEs (markdown links and `file.ext` mentions) that exist
neither beside the README nor from the repository root. Run outputs (runs/, timeseries/, ...)
and build/ paths are skipped. Usage: scripts/check_study_links.py [README ...]; exit 1 if any is missing."""
import re, os, sys, glob
root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
files = sys.argv[1:] or sorted(glob.glob(os.path.join(root, "studies/*/README.md")))
pat = re.compile(r'\]\(([^)#\s]+)[^)]*\)|(?<![\w/.-])((?:\.\./|\./)?[\w.+-]+(?:/[\w.+*-]+)*\.(?:md|toml|csv|cpp|h|sh|py|json|cmake|txt))\b')
skip = ('runs/', 'RUN/', 'R/', 'timeseries/', 'fields/', 'sampled/', 'snapshots/', 'points/', 'checkpoint/', 'MODEL/', 'OUT/', 'M/')
bare_ok = {'summary.json','case.resolved.toml','log.txt','sweep.csv','forces.csv','motion.csv','overset.csv','pantograph.csv','pcs.csv','surface_cp.csv','compare.json','comparison.csv','fields.pvd','model.json','report.html','case.toml','train.json'}
bad = 0
for f in files:
    d = os.path.dirname(f)
    for n, line in enumerate(open(f, encoding='utf-8'), 1):
        for m in pat.finditer(line):
            p = m.group(1) or m.group(2)
            if p.startswith(('http', 'mailto')) or p.startswith(skip) or 'runs/' in p or '*' in p or 'NNN' in p: continue
            if '/' not in p and (p in bare_ok or p.endswith(('.csv','.json'))):  # run outputs named bare
                if not os.path.exists(os.path.join(d, p)): continue
            cands = [os.path.join(d, p), os.path.join(root, p)]
            if p.startswith('build/'): continue
            if not any(os.path.exists(c) for c in cands):
                bad += 1
                print(f"{os.path.relpath(f, root)}:{n}: {p}")
print(f"{bad} missing", file=sys.stderr)
sys.exit(1 if bad else 0)

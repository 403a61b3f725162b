# predicted (new plan, empty store) / measured (the 2026-12-24 suite, physics v4) steps per run
import json, statistics as st, sys
new = json.load(open(sys.argv[1])); old = json.load(open(sys.argv[2]))
steady, other = [], []
for so, sn in zip(old['steps'], new['steps']):
    if 'runs' not in sn:
        print('%-20s not planned (needs the calibrations of earlier steps)' % so['study']); continue
    rs = []
    for ro, rn in zip(so['runs'], sn['runs']):
        assert ro['point'] == rn['point']
        x = rn['predicted']['steps'] / ro['measured']['steps']
        rs.append(x)
        (steady if rn['predicted']['steady_stop'] else other).append(x)
    print('%-20s n=%2d pred/meas median %.2f (%.2f-%.2f); within 30%%: %d' % (so['study'], len(rs), st.median(rs), min(rs), max(rs), sum(0.7 <= x <= 1.3 for x in rs)))
for name, v in (('steady-stop', steady), ('other', other)):
    if v: print('%s runs: n=%d median %.2f (%.2f-%.2f); within 30%%: %d' % (name, len(v), st.median(v), min(v), max(v), sum(0.7 <= x <= 1.3 for x in v)))

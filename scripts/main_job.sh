#!/usr/bin/env bash
# The main job on bundled data: build, then register the bundled SfM model (Strecha fountain
# cameras in an arbitrary frame) to its GPS fixes (3 of 11 wrong) with a certified optimum.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
data=data/strecha_fountain_gps
out=${1:-build/main_job}
echo "== certigeo register-gps --model $data/model --gps $data/gps.csv --epsilon 1.5 --out $out"
set +e
build/bin/certigeo register-gps --model "$data/model" --gps "$data/gps.csv" --epsilon 1.5 \
  --out "$out" > "$out.json"
code=$?
set -e
python3 - "$out.json" "$data/truth.json" <<'PY'
import json, sys
r, t = json.load(open(sys.argv[1])), json.load(open(sys.argv[2]))
print(f"status        {r['status']}")
print(f"inliers       {r['num_inliers']} of {r['num_points']} images (proven maximum {r['upper_bound']})")
print(f"wrong fixes   {[im['image'] for im in r['images'] if not im['inlier']]}"
      f"  (planted: {[t['names'][i] for i in t['wrong_fixes']]})")
print(f"scale         {r['model']['scale']:.4f}  (planted {t['scale']:.4f})")
print(f"search        {r['nodes']} nodes in {r['time_s']:.4f} s")
print(f"report        {sys.argv[1]}; transformed model in {sys.argv[1][:-5]}/")
PY
exit $code

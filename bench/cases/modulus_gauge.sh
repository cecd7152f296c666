#!/usr/bin/env bash
# The summary's moduli of every example with platens: elastic_modulus_Pa (platen strain) beside
# gauge_modulus_Pa (the rows at a quarter and three quarters of the height), for
# docs/validation.md. Usage: bench/cases/modulus_gauge.sh [BUILD_DIR]  (default build/release)
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build/release}
work=out/validation/modulus_gauge
mkdir -p "$work"
echo "| example | elastic_modulus_Pa (GPa) | gauge_modulus_Pa (GPa) | difference |"
echo "|---|---|---|---|"
for ex in elastic_block flaw_elastic single_flaw_dry single_flaw two_flaws_dry two_flaws two_flaws_permeable; do
    rm -rf "$work/$ex"
    "$build/ehmsph" run "examples/$ex.toml" --quiet --out "$work/$ex" --set output.images=false >/dev/null
    /usr/bin/python3 -c "
import json
s = json.load(open('$work/$ex/summary.json'))
e, g = s['elastic_modulus_Pa'], s['gauge_modulus_Pa']
print(f'| $ex | {e / 1e9:.3f} | {g / 1e9:.3f} | {100 * (e / g - 1):+.1f} % |')"
done

#!/usr/bin/env bash
# Study: Koyanagi test 1 against the grain-size scale in a narrow column
# (cases/studies/koyanagi_test1_column.toml: a cylinder of radius 0.06 m,
# 0.25 m deep), so that finer grains than the case's are affordable on
# 2 cores. radius_scale 1.6 / 1.0 / 0.8 put 3.1 / 5.0 / 6.3 grains across the
# 30 mm sphere (3.4k / 13.6k / ~27k grains). Each variant generates its bed
# once (cases/studies/generated/, by the inputs hash): about 2 / 8 / 20 min
# at a load average of 7 on 2 cores; the runs themselves take 7 s to a few
# minutes. The reference is the scene's [reference] (the measured 0.21 m);
# the column's walls confine more than the test's container, so read the
# trend between variants. Results: docs/koyanagi.md. Not run in CI.
set -euo pipefail
cd "$(dirname "$0")/../.."
exec soilpen study cases/studies/koyanagi_test1_column.toml \
    --vary bed.radius_scale=1.6,1.0,0.8 \
    --reference scene --jobs 1 \
    --out out/studies/koyanagi_test1_column "$@"

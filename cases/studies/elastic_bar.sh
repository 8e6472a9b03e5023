#!/usr/bin/env bash
# Study: the elastic bar of cases/studies/elastic_bar.toml against the FE
# element size, errors against the plane-wave solution (contact time 2L/c0,
# rebound speed v0). Seconds per variant. Results: docs/studies.md.
set -euo pipefail
cd "$(dirname "$0")/../.."
exec soilpen study cases/studies/elastic_bar.toml \
    --vary projectile.element_size=0.005,0.0025,0.00125,0.000833 \
    --reference bar --jobs 1 \
    --out out/studies/elastic_bar "$@"

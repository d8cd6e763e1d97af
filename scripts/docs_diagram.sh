#!/usr/bin/env bash
# Renders the design diagram docs/img/design_flow.png from its source docs/img/design_flow.dot.
# Needs graphviz (apt-get install graphviz); the PNG is committed, so builds do not need it.
set -euo pipefail
cd "$(dirname "$0")/.."
dot -Tpng -Gdpi=110 docs/img/design_flow.dot -o docs/img/design_flow.png
echo "docs/img/design_flow.png"

"""Scene keys given on a benchmark's command line as KEY=VALUE, for the benchmarks that take them."""
from __future__ import annotations

import yaml


def parse_keys(pairs) -> dict:
    """{KEY: VALUE} from strings "KEY=VALUE", each value read as YAML (so 0.1 is a number,
    lattice a string and "{amplitude: 0.001, seed: 1}" a mapping)."""
    return {k: yaml.safe_load(v) for k, v in (a.split("=", 1) for a in pairs)}

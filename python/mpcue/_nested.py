"""Nested tables (TOML, metrics.json) as flat dotted keys: the sweep's grid and result columns
and the report's metrics tables read them the same way."""


def flatten(table, prefix=""):
    """{dotted key: value} of a nested dict, in its order ("channels.f_y.rmse")."""
    out = {}
    for k, v in table.items():
        full = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flatten(v, full + "."))
        else:
            out[full] = v
    return out

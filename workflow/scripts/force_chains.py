"""Snakemake adapter: the network drops together (analysis/force_network.py summary)."""
from pathlib import Path

import pandas as pd

from penetration.analysis.force_network import summary
from penetration.runtime import atomic_path, logged, read_csv, write_json


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        window_s = snakemake.params.window_s
        drops = read_csv(snakemake.input.drops, dtype={"density_key": str}).set_index("density_key")
        features = read_csv(snakemake.input.features, dtype={"density_key": str})
        at_window = features.loc[(features["window_s"] - window_s).abs() < 1e-12].set_index("density_key")
        rows = []
        for key, path in zip(snakemake.params.density_keys, snakemake.input.statistics):
            statistics = read_csv(path)
            frame = statistics.iloc[(statistics["time_s"] - window_s).abs().argmin()]
            rows.append({"density_key": key, "density_kg_m3": drops.at[key, "density_kg_m3"],
                         "penetration_depth_m": drops.at[key, "penetration_depth_m"],
                         "y_at_window_end_m": at_window.at[key, "y_m"],
                         "chain_depth_at_window_end_m": frame["chain_depth_m"],
                         "coordination_at_window_end": frame["coordination_number"],
                         "top_decile_force_fraction_at_window_end": frame["top_decile_force_fraction"],
                         "max_chain_depth_m": statistics["chain_depth_m"].max(),
                         "statistics_file": Path(path).parent.name})
        table = pd.DataFrame(rows)
        result = summary(table) | {"window_s": window_s, "early_offset_s": snakemake.params.early_offset_s,
                                  "keys": list(snakemake.params.density_keys)}
        with atomic_path(snakemake.output.drops) as path:
            table.to_csv(path, index=False, float_format="%.9g")
        write_json(snakemake.output.summary, result)
        log.info("chain depth r = %.3f, y r = %.3f over %d drops", result["chain_depth"]["pearson_r"],
                 result["y_at_window_end"]["pearson_r"], result["drops"])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake

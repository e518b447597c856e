"""Snakemake adapter: the network drops together (analysis/force_chains.py)."""
from penetration.analysis import force_chains
from penetration.runtime import atomic_path, logged, read_csv, write_json


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        p = snakemake.params
        table = force_chains.network_drops(p.density_keys, [read_csv(path) for path in snakemake.input.statistics],
                                           read_csv(snakemake.input.drops, dtype={"density_key": str}),
                                           read_csv(snakemake.input.features, dtype={"density_key": str}),
                                           p.window_s, p.intruder_radius_m)
        result = force_chains.summary(table, p.window_s, p.early_offset_s)
        with atomic_path(snakemake.output.drops) as path:
            table.to_csv(path, index=False, float_format="%.9g")
        write_json(snakemake.output.summary, result)
        log.info("chain depth r = %.3f, y r = %.3f over %d drops; the chain reaches the floor in %d",
                 result["chain_depth"]["pearson_r"], result["y_at_window_end"]["pearson_r"], result["drops"],
                 result["chain_reaches_floor"])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake

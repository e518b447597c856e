"""Snakemake adapter of rule tex_force_chains: the report's force-network TeX (publish/force_chain_report.py)."""
from penetration.publish import force_chain_report
from penetration.runtime import logged, read_csv, read_json


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        outputs = {name: snakemake.output[name] for name in force_chain_report.FORCE_CHAIN_TEX_NAMES}
        if "summary" not in snakemake.input.keys():
            force_chain_report.write_force_chains_tex(None, None, [], snakemake.params.excess_factor, outputs)
            log.info("no force network: the campaign's drops are not LIGGGHTS drops")
            return
        records = [read_json(path) for path in snakemake.input.records]
        force_chain_report.write_force_chains_tex(read_json(snakemake.input.summary),
                                                  read_csv(snakemake.input.drops, dtype={"density_key": str}),
                                                  records, snakemake.params.excess_factor, outputs)
        log.info("force-chain TeX of %d drops", len(records))


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake

"""Snakemake adapter: wall and CPU time of the settle and of every drop, as a table and totals."""
from penetration.operations import costs
from penetration.analysis.dataset import density_key_of_path, load_stop
from penetration.runtime import atomic_path, logged, read_json, write_json


def main(snakemake):
    with logged(snakemake.log[0]) as log:
        i = snakemake.input
        stops = {density_key_of_path(p): load_stop(p) for p in i.stops}
        benchmarks = {density_key_of_path(p): costs.read_benchmark(p) for p in i.benchmarks}
        table = costs.drop_costs(stops, benchmarks)
        grain_counts = {read_json(p)["grain_count"] for p in i.beds}
        if len(grain_counts) != 1:
            raise ValueError(f"the beds hold different grain counts {sorted(grain_counts)}")
        settle_cpu, settle_measured = costs.recorded_cpu_time_s([read_json(p) for p in i.beds])
        fall_cpu, fall_measured = costs.recorded_cpu_time_s([read_json(p) for p in i.free_falls])
        totals = costs.summary(table, [costs.read_benchmark(p) for p in i.settle_benchmarks], grain_counts.pop(),
                               snakemake.params.timestep_s, settle_cpu, fall_cpu,
                               settle_cpu_time_measured=settle_measured, free_fall_cpu_time_measured=fall_measured)
        with atomic_path(snakemake.output.table) as tmp:
            table.to_csv(tmp, index=False, float_format="%.6g")
        write_json(snakemake.output.summary, totals)
        log.info("%d drops on %d bed(s): %.2f h of drop jobs, mean %.0f s, overhead %.1f %% of a job; "
                 "CPU: %.1f min (drops, free falls and settles)",
                 totals["drops"], totals["beds"], totals["drop_job_wall_time_total_s"] / 3600,
                 totals["drop_job_wall_time_mean_s"], 100 * totals["drop_overhead_fraction"],
                 totals["campaign_cpu_time_min"])


if __name__ == "__main__":
    main(snakemake)  # noqa: F821 - injected by Snakemake

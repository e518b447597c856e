"""The campaign's cost table: Snakemake benchmark files and stop records (issue 11)."""
import numpy as np
import pytest

from penetration.operations import costs
from penetration.runtime import MalformedFileError

pytestmark = pytest.mark.unit


def test_benchmark_file_is_read_with_units_and_missing_values(tmp_path):
    path = tmp_path / "rho_12.500.tsv"
    path.write_text("s\th:m:s\tmax_rss\tmax_vms\tmax_uss\tmax_pss\tio_in\tio_out\tmean_load\tcpu_time\n"
                    "102.23\t0:01:42\tNA\t628.57\t67.68\t89.10\t0.54\t8.82\t66.22\t68.06\n")
    values = costs.read_benchmark(path)
    assert values["job_wall_time_s"] == 102.23 and values["cpu_time_s"] == 68.06
    assert np.isnan(values["max_rss_MB"])


@pytest.mark.parametrize("text", ["", "s\tcpu_time\n", "wall\tcpu\n1\t2\n"])
def test_broken_benchmark_file_names_the_file(tmp_path, text):
    path = tmp_path / "rho_12.500.tsv"
    path.write_text(text)
    with pytest.raises(MalformedFileError, match="rho_12.500.tsv"):
        costs.read_benchmark(path)


def test_cost_summary_by_hand():
    stops = {"10.000": {"density_kg_m3": 10.0, "blocks_run": 4, "physical_time_s": 0.2, "stop_reason": "slowed",
                        "wall_time_s": 90.0},
             "40.000": {"density_kg_m3": 40.0, "blocks_run": 6, "physical_time_s": 0.3, "stop_reason": "slowed",
                        "wall_time_s": 138.0, "cpu_time_s": 120.0}}
    benchmarks = {"10.000": {"job_wall_time_s": 100.0, "cpu_time_s": 95.0, "max_rss_MB": 120.0},
                  "40.000": {"job_wall_time_s": 150.0, "cpu_time_s": 140.0, "max_rss_MB": 131.0}}
    table = costs.drop_costs(stops, benchmarks)
    totals = costs.summary(table, [{"job_wall_time_s": 50.0}], grain_count=99, timestep_s=1e-6)
    assert totals["drop_job_wall_time_total_s"] == 250.0
    assert totals["drop_overhead_fraction"] == pytest.approx((250 - 228) / 250)
    assert totals["wall_time_per_simulated_second"] == pytest.approx(228 / 0.5)
    # 0.5 s / 1e-6 s = 5e5 steps of 100 atoms, in 228 s of LIGGGHTS
    assert totals["atom_steps_per_second"] == pytest.approx(5e7 / 228)
    assert totals["serial_total_h"] == pytest.approx(300 / 3600)
    assert list(costs.by_stop_time(table)["drops"]) == [1, 1]
    # a drop without a CPU record leaves the CPU total unknown, not short
    assert np.isnan(totals["drop_liggghts_cpu_time_total_s"]) and np.isnan(totals["campaign_cpu_time_min"])
    stops["10.000"]["cpu_time_s"] = 80.0
    timed = costs.summary(costs.drop_costs(stops, benchmarks), [{"job_wall_time_s": 50.0}], 99, 1e-6,
                          settle_cpu_time_s=45.0, free_fall_cpu_time_s=15.0)
    assert timed["drop_liggghts_cpu_time_total_s"] == 200.0
    assert timed["campaign_cpu_time_min"] == pytest.approx((200 + 45 + 15) / 60)
    text = costs.costs_tex(costs.drop_costs(stops, benchmarks), timed)
    assert "\\CostCpuKnowntrue" in text and "\\newcommand{\\CostCampaignCpuMin}{4.3}" in text
    assert "\\CostCpuKnownfalse" in costs.costs_tex(table, totals) and "CostCampaignCpuMin" not in costs.costs_tex(table, totals)
    # independent beds: every settle counts
    two_beds = costs.summary(table, [{"job_wall_time_s": 50.0}, {"job_wall_time_s": 30.0}], 99, 1e-6)
    assert (two_beds["beds"], two_beds["settle_job_wall_time_s"]) == (2, 80.0)
    assert two_beds["serial_total_h"] == pytest.approx(330 / 3600)


def test_a_run_without_a_cpu_record_counts_with_its_wall_time_and_says_so():
    assert costs.recorded_cpu_time_s([{"wall_time_s": 10.0, "cpu_time_s": 8.0}]) == (8.0, True)
    assert costs.recorded_cpu_time_s([{"wall_time_s": 10.0, "cpu_time_s": 8.0}, {"wall_time_s": 5.0}]) == (13.0, False)
    assert costs.recorded_cpu_time_s([]) == (0.0, True)  # no shared free fall


def test_loop_rate_sums_the_loop_time_lines():
    log = ("Loop time of 7.09e-07 on 1 procs for 0 steps with 2700 atoms, finish time Sun Dec 13\n"
           "  50000     2701    0.098369537\n"
           "Loop time of 25 on 2 procs for 50000 steps with 2701 atoms, finish time Sun Dec 13\n"
           "Loop time of 20 on 2 procs for 50000 steps with 2701 atoms, finish time Sun Dec 13\n")
    rate = costs.loop_rate(log)
    assert rate["steps"] == 100000 and rate["procs"] == 2
    assert rate["atom_steps_per_second"] == pytest.approx(100000 * 2701 / (45 + 7.09e-7))
    assert np.isnan(costs.loop_rate("no loop here")["atom_steps_per_second"])

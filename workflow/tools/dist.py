"""make dist: the release archive (data packages, report, configs, integrity records), reproducible."""
import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from penetration.config import ConfigError, load_workflow_config  # noqa: E402
from penetration.operations import distribution  # noqa: E402

REPO = Path(__file__).resolve().parents[2]


def main(argv=None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--configfile", default="config.yaml")
    parser.add_argument("--out", default=None, help=f"the archive (default dist/{distribution.ARCHIVE_NAME}.tar.gz)")
    args = parser.parse_args(argv)
    try:
        config = load_workflow_config(args.configfile)
        entries = distribution.members(REPO, Path(config["results_dir"]))
    except (ConfigError, distribution.DistributionError) as error:
        raise SystemExit(f"dist: {error}") from None
    out = Path(args.out or REPO / "dist" / f"{distribution.ARCHIVE_NAME}.tar.gz")
    out.parent.mkdir(parents=True, exist_ok=True)
    made = distribution.write(out, entries)
    print(f"{made['path']}: {made['files']} files, {made['size_bytes'] / 1e6:.2f} MB, sha256 {made['sha256']}")


if __name__ == "__main__":
    main()

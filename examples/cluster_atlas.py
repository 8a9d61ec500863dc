"""Run a sweep (the atlas) with its Dask workers as SLURM or PBS jobs (dask-jobqueue), from a
login node: ``pip install -e '.[cluster]'``, then

    python examples/cluster_atlas.py slurm --jobs 20 --cores 16 --queue normal --account myproj \\
        --walltime 02:00:00 scenarios/sweeps/atlas.yaml

Each job is one node running ``--cores`` single-threaded Dask workers (one point each at a time);
the workers need drillctl installed (the same version) but no disk shared with this process: they
send each point's rows back, and this process writes the journal and summary.parquet under
``--out``. Stop it with Ctrl-C: the finished points are kept, and the same command resumes.
Nothing here runs on this project's CI (it needs a batch system); ``drillctl sweep --engine dask``
is tested on a LocalCluster (tests/sweep/test_atlas.py).
"""
from __future__ import annotations

import argparse
from pathlib import Path


def make_cluster(kind: str, args: argparse.Namespace):
    """A dask-jobqueue cluster of ``args.jobs`` batch jobs, each ``args.cores`` single-threaded workers."""
    import dask_jobqueue

    common = dict(cores=args.cores, processes=args.cores, memory=args.memory, walltime=args.walltime,
                  queue=args.queue, account=args.account)
    cluster = (dask_jobqueue.SLURMCluster(**common) if kind == "slurm"
               else dask_jobqueue.PBSCluster(resource_spec=f"select=1:ncpus={args.cores}:mem={args.memory}",
                                             **common))
    cluster.scale(jobs=args.jobs)
    return cluster


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("kind", choices=["slurm", "pbs"])
    ap.add_argument("sweep", type=Path)
    ap.add_argument("--jobs", type=int, default=4, help="batch jobs (nodes)")
    ap.add_argument("--cores", type=int, default=16, help="workers per job")
    ap.add_argument("--memory", default="32GB", help="memory per job")
    ap.add_argument("--walltime", default="01:00:00")
    ap.add_argument("--queue", default=None)
    ap.add_argument("--account", default=None)
    ap.add_argument("--out", type=Path, default=None)
    args = ap.parse_args()

    from distributed import Client

    from drillctl.sweep import default_out_dir, load_study, plan_sweep, run_sweep

    study = load_study(args.sweep)
    cluster = make_cluster(args.kind, args)
    try:
        with Client(cluster) as client:         # the jobs may queue for long: wait for the first
            client.wait_for_workers(1)
        plan = plan_sweep(study, args.out or default_out_dir(study))
        result = run_sweep(plan, engine="dask", scheduler=cluster.scheduler_address)
        print(f"ran {len(result.ran)} points, skipped {len(result.skipped)}; wrote "
              f"{', '.join(str(f) for f in result.files)}")
    finally:
        cluster.close()


if __name__ == "__main__":
    main()

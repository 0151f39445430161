"""hil_arm.campaign: many independent lockstep runs of an experiment (a grid and random
draws over named parameters), each a private hil-emulator daemon and hil-controller on
a Dask worker; results incremental and resumable. The command line is
`hilctl campaign FILE` or `/usr/bin/python3 -m hil_arm.campaign FILE`.

    from hil_arm import campaign
    c = campaign.load("configs/campaigns/tau-payload.yaml")
    store = campaign.run(c, out_dir="/tmp/tau-payload")            # a LocalCluster
    store = campaign.run(c, out_dir=..., scheduler="tcp://host:8786")
    print(campaign.format_table(c, store.rows.values(), store.summary()))
"""
from hil_arm.campaign.spec import CampaignError, expand, load  # noqa: F401
from hil_arm.campaign.report import format_table, plot, table_rows  # noqa: F401
from hil_arm.campaign.runner import run_one  # noqa: F401


def run(c, out_dir, scheduler=None, workers=None, resume=False, sequential=False,
        quiet=True, only=None):
    """Runs campaign `c` (from load) into `out_dir`; returns its ResultStore (`rows`,
    `summary()`). `only`: the indices of the runs to do (the rest are left out)."""
    from hil_arm.campaign.engine import run_campaign
    runs = expand(c)
    if only is not None:
        runs = [r for r in runs if r["index"] in set(only)]
    return run_campaign(c, runs, out_dir, scheduler, workers, resume, sequential, quiet)

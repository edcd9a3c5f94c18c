"""How long the tests wait for what they wait for (issue 24): a test waits for an event
(a line on a pipe, a row in a journal, a process gone, a file there); a bound is only how
long before it fails rather than hang, wide over the worst measured on a busy machine.

Measured at load average 12-14 on 2 cores (two spinners and the team's tests), where
`make test` is 3-4 times slower than quiet: a `bulletnav` subprocess that only starts and
fails took 3-25 s, one that runs a small campaign 20-60 s, and under `nice -n 19` beside
that load `bulletnav world check` of 7 files took over 60 s (it is 1 s quiet).
"""

HUNG = 900.0  # [s] a subprocess or a wait still going after this has hung

# dask's own timeouts (30 s to connect, 30 s without a word on a connection) are for a real
# network; on a loaded 2-core host a LocalCluster's worker process is slow to start and to
# answer. The tests wait for the cluster's events, so only a hang should end them.
DASK_PATIENT = {"distributed.comm.timeouts.connect": f"{HUNG:g}s",
                "distributed.comm.timeouts.tcp": f"{HUNG:g}s"}

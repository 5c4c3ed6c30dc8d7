"""``hbcont study --scheduler``: a Dask client for an existing cluster, or a LocalCluster of N worker processes.

Dask is optional (``pip install "hbcont[dask]"``) and imported only here, only when asked for.
"""
from __future__ import annotations

import contextlib
import logging

from .runtime import UsageError

#: how long to wait for a scheduler before giving up
CONNECT_TIMEOUT = "20s"


def _local_workers(address: str) -> int:
    text = address.partition(":")[2]
    try:
        n = int(text)
    except ValueError:
        n = 0
    if n < 1:
        raise UsageError(f"--scheduler {address}: use local:N with N >= 1 worker processes, e.g. local:2")
    return n


@contextlib.contextmanager
def dask_client(address: str):
    """A ``dask.distributed.Client`` for ``address``, closed (with its LocalCluster) on exit.

    Parameters
    ----------
    address : str
        ``tcp://host:port`` (or any address Dask accepts) of a running scheduler, or
        ``local:N``: start a ``LocalCluster`` of N single-threaded worker processes here.

    Yields
    ------
    dask.distributed.Client

    Raises
    ------
    UsageError
        Dask is not installed, ``local:N`` is malformed, or the scheduler cannot be reached.
    """
    n = _local_workers(address) if address.startswith("local:") else None   # before the slow import
    try:
        from dask.distributed import Client, LocalCluster
    except ImportError:
        raise UsageError('--scheduler needs Dask: pip install "hbcont[dask]" (dask and distributed)') from None
    if n is not None:
        with LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None,
                          silence_logs=logging.ERROR) as cluster, \
                Client(cluster) as client:
            yield client
        return
    try:
        client = Client(address, timeout=CONNECT_TIMEOUT)
    except (OSError, TimeoutError, ValueError) as exc:
        raise UsageError(f"--scheduler {address}: cannot reach a Dask scheduler there ({exc})") from None
    with client:
        yield client


__all__ = ["dask_client"]

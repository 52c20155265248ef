"""Where a study's tasks run, checked before any cluster starts: a local cluster the machine
cannot carry, a run of starts that would take hours, a scheduler address that is not one, and
a scheduler that is not there or not Dask at all: one line each, exit 2 (bad input) or 1."""

from __future__ import annotations

import socket
import threading
import time

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dwbopt.io.examples import example
from dwbopt.studies import engine

from ..helpers import run_cli

PROBLEM = str(example("fs_fvsa_two_ways.yaml"))


def _one_line(err: str) -> str:
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    return lines[0]


@pytest.mark.parametrize("command", [["explore", PROBLEM, "--starts", "4"], ["pareto", str(example(
    "mori2014_pareto.yaml"))]])
def test_more_local_workers_than_the_machine_carries_is_refused_at_once(tmp_path, command):
    t0 = time.perf_counter()
    code, _, err = run_cli([*command, "--workers", "1000", "--out", str(tmp_path / "o")])
    assert code == 2 and "--workers: at most" in _one_line(err)
    assert time.perf_counter() - t0 < 2.0 and not (tmp_path / "o").exists()


def test_local_workers_beyond_the_available_memory_are_refused(tmp_path, monkeypatch):
    monkeypatch.setattr(engine, "available_mb", lambda: 200.0)
    code, _, err = run_cli(["explore", PROBLEM, "--workers", "2", "--out", str(tmp_path / "o")])
    assert code == 2 and "need about 300 MB" in _one_line(err)


def test_a_run_of_starts_that_would_take_hours_is_refused(tmp_path):
    code, _, err = run_cli(["explore", PROBLEM, "--starts", "10000000", "--out", str(tmp_path / "o")])
    assert code == 2 and "--starts: at most 100000" in _one_line(err)


@settings(max_examples=40, deadline=None)
@given(st.one_of(
    st.text(max_size=30).filter(lambda t: "://" not in t),
    st.builds(lambda p, h, port: f"{p}://{h}:{port}",
              st.sampled_from(["tcp", "tls"]), st.sampled_from(["127.0.0.1", "", "host"]),
              st.one_of(st.integers(max_value=0), st.integers(min_value=65536),
                        st.text(alphabet="abc-", min_size=1, max_size=4))),
    st.builds(lambda p: f"{p}://127.0.0.1:8786", st.sampled_from(["http", "ftp", "TCP", ""]))))
def test_an_address_that_is_not_a_schedulers_is_bad_input(address):
    assert engine.address_problem(address) is not None


@pytest.mark.parametrize("address", ["tcp://127.0.0.1:8786", "tls://scheduler.example:8786",
                                     "tcp://[::1]:8786", "inproc://10.0.0.1/1234/1"])
def test_real_addresses_pass_the_check(address):
    assert engine.address_problem(address) is None


def test_a_malformed_scheduler_is_one_line_and_exit_2(tmp_path):
    code, _, err = run_cli(["explore", PROBLEM, "--scheduler", "127.0.0.1:8786",
                            "--out", str(tmp_path / "o")])
    assert code == 2 and "--scheduler: '127.0.0.1:8786' is not a scheduler address" in _one_line(err)


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_a_scheduler_that_is_not_there_is_one_line_and_exit_1(tmp_path, monkeypatch):
    monkeypatch.setattr(engine, "CONNECT_SECONDS", 2.0)
    t0 = time.perf_counter()
    code, _, err = run_cli(["explore", PROBLEM, "--starts", "2", "--scheduler",
                            f"tcp://127.0.0.1:{_free_port()}", "--out", str(tmp_path / "o")])
    assert code == 1 and "cannot reach a Dask scheduler at tcp://127.0.0.1:" in _one_line(err)
    assert time.perf_counter() - t0 < 20.0


def test_a_server_that_is_not_dask_is_one_line_and_exit_1(tmp_path, monkeypatch):
    """A web server (or anything else) on the port: no decoding of its bytes as Dask's, no
    MemoryError."""
    monkeypatch.setattr(engine, "CONNECT_SECONDS", 2.0)
    server = socket.socket()
    server.bind(("127.0.0.1", 0))
    server.listen()
    stop = threading.Event()

    def answer() -> None:
        server.settimeout(0.2)
        while not stop.is_set():
            try:
                conn, _ = server.accept()
            except OSError:
                continue
            with conn:
                conn.sendall(b"HTTP/1.0 200 OK\r\n\r\n" + b"\xff" * 4096)

    thread = threading.Thread(target=answer, daemon=True)
    thread.start()
    try:
        code, _, err = run_cli(["explore", PROBLEM, "--starts", "2", "--scheduler",
                                f"tcp://127.0.0.1:{server.getsockname()[1]}",
                                "--out", str(tmp_path / "o")])
    finally:
        stop.set()
        thread.join()
        server.close()
    assert code == 1 and "cannot reach a Dask scheduler" in _one_line(err)

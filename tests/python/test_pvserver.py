"""Client/server: `mpiexec -n 2 pvserver` on 127.0.0.1 (a free port), a pvpython
client loads the plugin on the server (LoadPlugin(..., remote=True)), runs the
filter there (the Cornell box source is on server process 0, process 1 owns no
cell) and fetches the result, which must equal a serial run on the client to
1e-12 relative. The server is always killed: the test cannot hang.
"""
import os
import signal
import socket
import subprocess
import sys
import threading
import time

here = os.path.dirname(os.path.abspath(__file__))
ENV = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}

with socket.socket() as s:
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]

server = subprocess.Popen(
    ["mpiexec", "--allow-run-as-root", "--oversubscribe", "-n", "2", "pvserver",
     "--server-port=%d" % port, "--force-offscreen-rendering"],
    stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, env=ENV,
    start_new_session=True)
lines = []
ready = threading.Event()


def drain():
    for line in server.stdout:
        lines.append(line)
        if "Accepting connection" in line:
            ready.set()


threading.Thread(target=drain, daemon=True).start()
status = 1
try:
    if not ready.wait(120):
        raise AssertionError("FAIL: pvserver did not start:\n" + "".join(lines))
    print("ok - pvserver (2 processes) listens on 127.0.0.1:%d" % port)
    client = subprocess.run(
        ["pvpython", os.path.join(here, "pvserver_client.py"), str(port)],
        stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True, timeout=300,
        env=ENV)
    print(client.stdout)
    if client.returncode != 0 or "HEMIRAD-PVSERVER OK" not in client.stdout:
        print("".join(lines))
        raise AssertionError("FAIL: the client exited %d" % client.returncode)
    status = 0
finally:
    if server.poll() is None:
        os.killpg(server.pid, signal.SIGTERM)
        try:
            server.wait(15)
        except subprocess.TimeoutExpired:
            os.killpg(server.pid, signal.SIGKILL)
            server.wait(15)
sys.exit(status)

#!/usr/bin/env python3
"""stalled_uploads.py — N connections that each POST a large body and stall.

    stalled_uploads.py PORT PID [N] [DECLARED] [SENT] [SECONDS] [HEADER...]

(STALL_PATH in the environment: the path posted to, default /v1/jobs.)

Opens N connections to 127.0.0.1:PORT at once; each sends a request line,
"Content-Length: DECLARED" and the extra HEADERs, then SENT bytes of the body
(as fast as the daemon takes them) and stalls, never sending the rest. Reads
whatever the daemon answers, for at most SECONDS in all. Meanwhile samples
VmRSS of the daemon (PID) from /proc. Prints one line:

    answered=K statuses=401,401,... slowest=S rss_start_kb=A rss_max_kb=B

(answered: connections that got a status line; slowest: the latest of those
answers in seconds after its connection opened, -1 when none came). Standard
library only; talks to the loopback only; stops by itself.
"""
import os
import selectors
import socket
import sys
import time


def rss_kb(pid):
    try:
        with open(f"/proc/{pid}/status") as f:
            for line in f:
                if line.startswith("VmRSS:"):
                    return int(line.split()[1])
    except OSError:
        pass
    return -1


def main():
    port, pid = int(sys.argv[1]), int(sys.argv[2])
    n = int(sys.argv[3]) if len(sys.argv) > 3 else 40
    declared = int(sys.argv[4]) if len(sys.argv) > 4 else 16 << 20
    sent_max = int(sys.argv[5]) if len(sys.argv) > 5 else 1 << 20
    seconds = float(sys.argv[6]) if len(sys.argv) > 6 else 10
    extra = "".join(h + "\r\n" for h in sys.argv[7:])
    path = os.environ.get("STALL_PATH", "/v1/jobs")
    head = (f"POST {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: application/json\r\n"
            f"Content-Length: {declared}\r\n{extra}\r\n").encode()
    chunk = b" " * 65536

    rss_start = rss_kb(pid)
    rss_max = rss_start
    sel = selectors.DefaultSelector()
    conns = []
    t0 = time.monotonic()
    for _ in range(n):
        s = socket.create_connection(("127.0.0.1", port), timeout=5)
        s.setblocking(False)
        c = {"sock": s, "t0": time.monotonic(), "out": head, "sent": 0, "got": b"",
             "answer_at": None, "open": True}
        conns.append(c)
        sel.register(s, selectors.EVENT_READ | selectors.EVENT_WRITE, c)

    deadline = t0 + seconds
    while time.monotonic() < deadline:
        rss_max = max(rss_max, rss_kb(pid))
        live = [c for c in conns if c["open"]]
        if not live:
            break
        # done when every connection has its answer (or is gone)
        if all(c["answer_at"] is not None for c in live):
            break
        for key, events in sel.select(timeout=0.05):
            c = key.data
            s = c["sock"]
            if events & selectors.EVENT_READ:
                try:
                    data = s.recv(65536)
                except (ConnectionResetError, BrokenPipeError):
                    data = b""
                if data:
                    c["got"] += data
                    if c["answer_at"] is None and b"\r\n" in c["got"]:
                        c["answer_at"] = time.monotonic() - c["t0"]
                else:
                    c["open"] = False
                    sel.unregister(s)
                    continue
            if events & selectors.EVENT_WRITE:
                if not c["out"] and c["sent"] < sent_max:
                    c["out"] = chunk[: min(len(chunk), sent_max - c["sent"])]
                    c["sent"] += len(c["out"])
                if c["out"]:
                    try:
                        k = s.send(c["out"])
                        c["out"] = c["out"][k:]
                    except (BlockingIOError, InterruptedError):
                        pass
                    except (ConnectionResetError, BrokenPipeError):
                        c["open"] = False
                        sel.unregister(s)
                        continue
                if not c["out"] and c["sent"] >= sent_max:
                    sel.modify(s, selectors.EVENT_READ, c)  # stall
    # hold the stalled connections a moment longer: the daemon's memory with them open
    hold_until = min(deadline, time.monotonic() + 1.0)
    while time.monotonic() < hold_until:
        rss_max = max(rss_max, rss_kb(pid))
        time.sleep(0.05)

    statuses = []
    slowest = -1.0
    answered = 0
    for c in conns:
        line = c["got"].split(b"\r\n", 1)[0].decode("latin-1")
        parts = line.split()
        if len(parts) >= 2 and parts[0].startswith("HTTP/"):
            answered += 1
            statuses.append(parts[1])
            slowest = max(slowest, c["answer_at"])
        elif not c["open"]:
            # closed (or reset) by the server before an answer was read
            statuses.append("closed")
        else:
            statuses.append("-")
        c["sock"].close()
    print(f"answered={answered} statuses={','.join(statuses)} slowest={slowest:.3f} "
          f"rss_start_kb={rss_start} rss_max_kb={rss_max}")


if __name__ == "__main__":
    main()

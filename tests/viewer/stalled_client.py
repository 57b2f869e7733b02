#!/usr/bin/env python3
"""A Foxglove WebSocket client that subscribes to one topic and then reads nothing for a while: the
slow client the viewer must not let hold up the others or grow without bound. Prints the channel
id it subscribed to, then sleeps; its socket's receive buffer fills and the viewer's writes stall.

    stalled_client.py HOST PORT TOPIC SECONDS
"""
import base64
import json
import os
import socket
import struct
import sys
import time

host, port, topic, seconds = sys.argv[1], int(sys.argv[2]), sys.argv[3], float(sys.argv[4])
s = socket.create_connection((host, port), timeout=30)
s.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 64 * 1024)  # small: the stall comes soon
key = base64.b64encode(os.urandom(16)).decode()
s.sendall((f"GET / HTTP/1.1\r\nHost: {host}:{port}\r\nUpgrade: websocket\r\nConnection: Upgrade\r\n"
           f"Sec-WebSocket-Key: {key}\r\nSec-WebSocket-Version: 13\r\n"
           f"Sec-WebSocket-Protocol: foxglove.websocket.v1\r\n\r\n").encode())
buf = b""
while b"\r\n\r\n" not in buf:
    buf += s.recv(4096)
head, buf = buf.split(b"\r\n\r\n", 1)
if b" 101 " not in head.split(b"\r\n")[0] or b"foxglove.websocket.v1" not in head:
    sys.exit(f"stalled_client: handshake refused: {head!r}")


def frame():
    """The next whole message (its fragments joined): opcode, payload."""
    op, data = raw_frame()
    while not fin:
        _, more = raw_frame()
        data += more
    return op, data


fin = True


def raw_frame():
    global buf, fin
    while True:
        if len(buf) >= 2:
            n, off = buf[1] & 0x7F, 2
            if n == 126:
                n, off = struct.unpack(">H", buf[2:4])[0], 4
            elif n == 127:
                n, off = struct.unpack(">Q", buf[2:10])[0], 10
            if len(buf) >= off + n:
                fin, op, data, buf = bool(buf[0] & 0x80), buf[0] & 0x0F, buf[off:off + n], buf[off + n:]
                return op, data
        buf += s.recv(65536)


def send_text(text):
    data, mask = text.encode(), os.urandom(4)
    masked = bytes(b ^ mask[i % 4] for i, b in enumerate(data))
    hdr = bytes([0x81]) + (bytes([0x80 | len(data)]) if len(data) < 126
                           else bytes([0x80 | 126]) + struct.pack(">H", len(data)))
    s.sendall(hdr + mask + masked)


deadline = time.time() + 60
while time.time() < deadline:
    op, data = frame()
    if op != 1:
        continue
    msg = json.loads(data)
    ch = [c for c in msg.get("channels", []) if msg.get("op") == "advertise" and c["topic"] == topic]
    if ch:
        send_text(json.dumps({"op": "subscribe", "subscriptions": [{"id": 7, "channelId": ch[0]["id"]}]}))
        print(ch[0]["id"], flush=True)
        break
else:
    sys.exit(f"stalled_client: '{topic}' was never advertised")
time.sleep(seconds)  # reads nothing

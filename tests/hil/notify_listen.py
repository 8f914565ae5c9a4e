# A NOTIFY_SOCKET for cfeard inside the UML guest: binds a datagram socket at argv[1] and appends
# every message (READY=1, STATUS=…) as one line to argv[2] until killed.
import socket
import sys

sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
sock.bind(sys.argv[1])
with open(sys.argv[2], "a", buffering=1) as out:
    while True:
        out.write(sock.recv(4096).decode("utf-8", "replace").replace("\n", " ") + "\n")

"""The meshcat server, bound to loopback: `python -m nlmanip_viewer_meshcat.bridge [PORT]`.

meshcat 0.3.2's web server calls `app.listen(port)`, which listens on every interface; here
tornado's `listen` is made to bind 127.0.0.1 before the bridge starts, so nothing nlmanip
opens is reachable from another machine. Prints `zmq_url=…` and `web_url=…` and serves until
terminated or until its standard input closes: the viewer that started it holds that pipe, so
a parent killed without cleaning up (SIGKILL, a crash) takes its server with it.
"""

from __future__ import annotations

import os
import sys
import threading
from typing import Any

LOOPBACK = "127.0.0.1"


def main(argv: list[str]) -> int:
    import tornado.web
    from meshcat.servers.zmqserver import ZMQWebSocketBridge

    listen = tornado.web.Application.listen

    def loopback_listen(self: Any, port: int, address: str = "", **kwargs: Any) -> Any:
        return listen(self, port, address=LOOPBACK, **kwargs)

    tornado.web.Application.listen = loopback_listen  # type: ignore[method-assign,assignment]
    port = int(argv[0]) if argv else None
    bridge = ZMQWebSocketBridge(host=LOOPBACK, port=port)
    print(f"zmq_url={bridge.zmq_url}", flush=True)
    print(f"web_url={bridge.web_url}", flush=True)
    threading.Thread(target=_exit_with_parent, daemon=True).start()
    bridge.run()
    return 0


def _exit_with_parent() -> None:
    sys.stdin.read()
    os._exit(0)


if __name__ == "__main__":
    raise SystemExit(main(sys.argv[1:]))

"""A cosmic-ray HTTP worker listening on loopback only (``cosmic-ray http-worker`` listens on
every interface): ``python mutation/worker.py PORT``, run in the copy it mutates."""
import sys

from aiohttp import web
from cosmic_ray.distribution.http import handle_mutate_and_test

app = web.Application()
app.add_routes([web.post("/", handle_mutate_and_test)])
web.run_app(app, host="127.0.0.1", port=int(sys.argv[1]), print=None)

"""``ovsg serve``: ground queries over HTTP with scenes loaded once (FastAPI + uvicorn, the ``serve`` extra)."""

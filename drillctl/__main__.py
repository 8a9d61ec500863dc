"""``python -m drillctl``: the same command line as ``drillctl``."""
from .cli import app

if __name__ == "__main__":
    app(prog_name="drillctl")

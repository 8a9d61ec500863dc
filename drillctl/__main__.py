"""``python -m drillctl``: the same command line as ``drillctl``."""
from .cli import app, interrupts

if __name__ == "__main__":
    interrupts.install()
    app(prog_name="drillctl")

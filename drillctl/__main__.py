"""``python -m drillctl``: the same command line as ``drillctl``."""
from .cli import main

if __name__ == "__main__":
    main()

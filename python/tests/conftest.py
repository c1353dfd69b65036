import os

import pytest

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
BLOCKSWORLD = os.path.join(REPO, "domains", "blocksworld.clp")


@pytest.fixture
def env():
    import clipsx

    e = clipsx.Environment()
    e.capture_output()
    return e

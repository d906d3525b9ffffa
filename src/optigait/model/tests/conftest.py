import pytest

from optigait.model import Model


@pytest.fixture(scope="session")
def model() -> Model:
    return Model()

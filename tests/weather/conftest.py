from pathlib import Path

import pytest

DATA = Path(__file__).resolve().parents[1] / "data" / "weather"
UV = DATA / "uv_on_different_levels.grib"
ERA5 = DATA / "era5-levels-members.grib"

pytest.importorskip("cfgrib")
pytest.importorskip("xarray")


@pytest.fixture(autouse=True)
def _no_distributed_locks():
    """xarray writes NetCDF under a Dask distributed lock when a distributed client is the
    default scheduler (a sweep test elsewhere in the same worker may leave one): write and
    read these tests' small files under the synchronous scheduler."""
    try:
        import dask
    except ImportError:
        yield
        return
    with dask.config.set(scheduler="synchronous"):
        yield

from pathlib import Path

import pytest

DATA = Path(__file__).resolve().parents[1] / "data" / "weather"
UV = DATA / "uv_on_different_levels.grib"
ERA5 = DATA / "era5-levels-members.grib"

pytest.importorskip("cfgrib")
pytest.importorskip("xarray")

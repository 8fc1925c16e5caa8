"""Real weather: gridded winds and temperatures on pressure levels (GRIB, NetCDF).

``grid`` is the core (a regular longitude/latitude grid per member and its interpolation,
plain numpy on SI floats), ``read`` the edge that opens files with xarray and cfgrib, and
``route`` the wind and air along a great circle at the times the aircraft is there.
"""

from .grid import Conditions, Levels, OutsideError, WeatherGrid
from .read import WeatherFileError, WeatherSource, read_weather

__all__ = ["Conditions", "Levels", "OutsideError", "WeatherFileError", "WeatherGrid",
           "WeatherSource", "read_weather"]

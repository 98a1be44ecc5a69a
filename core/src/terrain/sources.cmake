# terrain: explicit lists; a file is part of the library only when it is named here.
set(RFM_TERRAIN_SOURCES
  src/terrain/dem.cpp
  src/terrain/dem_intersection.cpp
)
# Headers of the library's own use: not installed.
set(RFM_TERRAIN_PRIVATE_HEADERS
)
# The public API of terrain: installed.
set(RFM_TERRAIN_HEADERS
  include/rfm/terrain.hpp
  include/rfm/terrain/dem.hpp
  include/rfm/terrain/dem_intersection.hpp
)

# The folder the GDAL we build against searches for plugins when
# GDAL_DRIVER_PATH is not set: GDAL compiles it into libgdal (GDAL >= 3.5
# built with CMake: INSTALL_PLUGIN_FULL_DIR; Debian 12:
# /usr/lib/x86_64-linux-gnu/gdalplugins). Sets `out_var` to that folder, or to
# GDAL's prefix + lib/gdalplugins when the library does not name one (older
# autotools builds searched there).
function(rfm_gdal_plugin_dir out_var)
  set(lib "")
  foreach(prop IMPORTED_LOCATION_RELEASE IMPORTED_LOCATION_RELWITHDEBINFO
               IMPORTED_LOCATION_NONE IMPORTED_LOCATION IMPORTED_LOCATION_NOCONFIG)
    get_target_property(loc GDAL::GDAL ${prop})
    if(loc AND EXISTS "${loc}")
      set(lib "${loc}")
      break()
    endif()
  endforeach()
  set(found "")
  if(lib)
    get_filename_component(lib "${lib}" REALPATH)
    # Absolute paths ending in /gdalplugins among the library's strings.
    file(STRINGS "${lib}" candidates REGEX "^/[^ ]*/gdalplugins/?$")
    foreach(c IN LISTS candidates)
      string(REGEX REPLACE "/$" "" c "${c}")
      set(found "${c}")
      break()
    endforeach()
  endif()
  if(NOT found)
    get_filename_component(libdir "${lib}" DIRECTORY)
    if(libdir)
      set(found "${libdir}/gdalplugins")
    else()
      set(found "${CMAKE_INSTALL_FULL_LIBDIR}/gdalplugins")
    endif()
  endif()
  set(${out_var} "${found}" PARENT_SCOPE)
endfunction()

# libsprung_models: metrics and plots for any model (analysis/) and the source documents' robots
# (robots/). Everything here reaches the engine through its public headers (include/sprung/*.h)
# and libsprung only: no include path into engine/.
file(GLOB SPRUNG_MODELS_SOURCES CONFIGURE_DEPENDS ${PROJECT_SOURCE_DIR}/robots/*.c ${PROJECT_SOURCE_DIR}/analysis/*.c)

add_library(sprung_models_obj OBJECT ${SPRUNG_MODELS_SOURCES})
target_include_directories(sprung_models_obj PRIVATE ${PROJECT_SOURCE_DIR}/include ${PROJECT_BINARY_DIR}/include)
target_compile_definitions(sprung_models_obj PRIVATE _DEFAULT_SOURCE SPRUNG_BUILDING)
# the compiled-in last resort for spr_data_dir(): the source tree's data/ (an installed library
# looks beside itself first, in <prefix>/share/sprung/data)
set(SPRUNG_DATA_DIR "${PROJECT_SOURCE_DIR}/data" CACHE PATH "Default data directory (holds gait/*.csv)")
target_compile_definitions(sprung_models_obj PRIVATE SPRUNG_DATA_DIR="${SPRUNG_DATA_DIR}"
                           SPRUNG_DATA_RELDIR="${CMAKE_INSTALL_DATADIR}/sprung/data")
target_compile_options(sprung_models_obj PRIVATE ${SPRUNG_C_FLAGS})
set_target_properties(sprung_models_obj PROPERTIES C_VISIBILITY_PRESET hidden)

# the JSON writer (json/, on libcjson): compiled in, not exported
target_include_directories(sprung_models_obj PRIVATE ${PROJECT_SOURCE_DIR}/json)
target_link_libraries(sprung_models_obj PRIVATE PkgConfig::CJSON)

add_library(sprung_models SHARED $<TARGET_OBJECTS:sprung_models_obj> $<TARGET_OBJECTS:sprung_json>)
add_library(sprung::models ALIAS sprung_models)
target_link_libraries(sprung_models PUBLIC sprung PRIVATE PkgConfig::CJSON ${CMAKE_DL_LIBS} m)
set_target_properties(sprung_models PROPERTIES VERSION ${PROJECT_VERSION} SOVERSION ${SPRUNG_MODELS_SOVERSION}
                                               EXPORT_NAME models)

add_library(sprung_models_static STATIC $<TARGET_OBJECTS:sprung_models_obj> $<TARGET_OBJECTS:sprung_json>)
target_link_libraries(sprung_models_static PUBLIC sprung_static PkgConfig::CJSON ${CMAKE_DL_LIBS} m)

# cairo (optional): PDF figures (spr_plot_pdf, --plot FILE.pdf)
pkg_check_modules(CAIRO QUIET IMPORTED_TARGET cairo-pdf)
if(CAIRO_FOUND)
  message(STATUS "cairo found: PDF figures (--plot FILE.pdf)")
  target_compile_definitions(sprung_models_obj PRIVATE SPRUNG_HAVE_CAIRO)
  target_link_libraries(sprung_models_obj PRIVATE PkgConfig::CAIRO)
  target_link_libraries(sprung_models PRIVATE PkgConfig::CAIRO)
  target_link_libraries(sprung_models_static PRIVATE PkgConfig::CAIRO)
else()
  message(STATUS "cairo not found (pkg-config cairo-pdf; Debian: libcairo2-dev): figures are SVG only, "
                 "--plot FILE.pdf reports that PDF is unavailable")
endif()

# On-board code reads on-board setup: no drone service (detector, estimator, avoidance) links the
# trial runner, scoring or the world's renderer/simulator; and the world's services (sim, pilot,
# ground-truth logger) read plain scenario files without the trial runner. Checked two ways:
#   1. CMake's link graph: every target a service links, transitively (LINK_LIBRARIES and
#      INTERFACE_LINK_LIBRARIES, aliases resolved, $<LINK_ONLY:> unwrapped), written at configure
#      time to service_links/<service>.txt; the test refuses orcamesh_trial*,
#      orcamesh_scoring* and orcamesh_world (the renderer and dynamics; orcamesh_world_scenario,
#      the scenario description alone, is allowed).
#   2. The binaries: the orcamesh libraries are static (OrcameshHelpers' orcamesh_library), so
#      `ldd` cannot see them; the honest equivalent is the symbols linked in: `nm -C
#      --defined-only` must show none of orcamesh::trial::, orcamesh::scoring::,
#      orcamesh::world::Renderer / World / Pilot, and must show orcamesh::drone::load_drone_setup
#      (so the check is not vacuous). ldd is run too: no liborcamesh_* shared library at all.
set(orcamesh_drone_services orcamesh_detector orcamesh_estimator avoidance_service)
set(orcamesh_world_services orcamesh_sim orcamesh_pilot groundtruth_logger)

function(orcamesh_link_closure target out_var)
  set(seen "")
  set(todo ${target})
  while(todo)
    list(POP_FRONT todo item)
    if(item MATCHES "^\\$<LINK_ONLY:(.+)>$")
      set(item "${CMAKE_MATCH_1}")
    endif()
    if(NOT TARGET "${item}")
      continue()
    endif()
    get_target_property(aliased "${item}" ALIASED_TARGET)
    if(aliased)
      set(item "${aliased}")
    endif()
    if(item IN_LIST seen)
      continue()
    endif()
    list(APPEND seen "${item}")
    get_target_property(type "${item}" TYPE)
    set(deps "")
    if(NOT type STREQUAL "INTERFACE_LIBRARY")
      get_target_property(direct "${item}" LINK_LIBRARIES)
      if(direct)
        list(APPEND deps ${direct})
      endif()
    endif()
    get_target_property(iface "${item}" INTERFACE_LINK_LIBRARIES)
    if(iface)
      list(APPEND deps ${iface})
    endif()
    list(APPEND todo ${deps})
  endwhile()
  list(REMOVE_ITEM seen "${target}")
  list(SORT seen)
  set(${out_var} "${seen}" PARENT_SCOPE)
endfunction()

set(service_args "")
foreach(kind drone world)
  foreach(service IN LISTS orcamesh_${kind}_services)
    if(NOT TARGET ${service})
      continue()
    endif()
    orcamesh_link_closure(${service} closure)
    list(JOIN closure "\n" closure_text)
    set(links_file ${CMAKE_CURRENT_BINARY_DIR}/service_links/${service}.txt)
    file(WRITE ${links_file} "${closure_text}\n")
    list(APPEND service_args ${kind} ${service} ${links_file} $<TARGET_FILE:${service}>)
  endforeach()
endforeach()

if(service_args)
  add_test(NAME link.drone_services_link_no_trial_scoring_or_renderer_world_services_no_trial
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/drone_service_links_test.sh ${service_args})
  set_tests_properties(link.drone_services_link_no_trial_scoring_or_renderer_world_services_no_trial
                       PROPERTIES LABELS "link;drone" TIMEOUT 120)
endif()

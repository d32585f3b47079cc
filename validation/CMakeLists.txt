add_subdirectory(reference)
add_subdirectory(kasama)
add_subdirectory(porous_dam_break)
add_subdirectory(dam_break)

skyray_add_subdirs()

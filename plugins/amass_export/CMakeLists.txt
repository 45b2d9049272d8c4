s4d_add_plugin(s4d_amass_export SOURCES amass_plugin.cpp amass_plugin.h amass_writer.cpp amass_writer.h
               npz_lite.cpp npz_lite.h amass_plugin.json)

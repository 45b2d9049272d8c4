s4d_add_plugin(s4d_openpose_import SOURCES openpose_plugin.cpp openpose_plugin.h openpose_reader.cpp
               openpose_reader.h openpose_plugin.json)

# brdf: BSDFs in the local shading frame, their SH tables, and the material table the scene loader is given.
add_library(trc_brdf STATIC brdf_sh_table.cpp diffuse.cpp ggx.cpp lobe_albedo.cpp material_table.cpp phong.cpp roughness_sh_table.cpp textured_material.cpp)
target_link_libraries(trc_brdf PUBLIC trc_scene trc_sh trc_image)

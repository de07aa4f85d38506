pub mod reference_scene;

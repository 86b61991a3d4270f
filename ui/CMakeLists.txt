# The Qt 6 widgets (implab_ui) are added with the desktop program.

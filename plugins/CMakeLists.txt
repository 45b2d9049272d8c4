# Plugins: the interface and example plugins are not written yet (see the packaging and plugins issue).

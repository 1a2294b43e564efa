# Builds toon_material.so against an installed mirage with pkg-config:
#
#     PKG_CONFIG_PATH=<mirage prefix>/lib/pkgconfig make
#     PKG_CONFIG_PATH=<mirage prefix>/lib/pkgconfig make install   # into mirage's own folders
#
# Without installing: mirage -L . -I . scene.mi
PKG_CONFIG ?= pkg-config
CXX ?= c++
CXXFLAGS ?= -O2 -Wall -Wextra

SHADER_CFLAGS := $(shell $(PKG_CONFIG) --cflags mirage-shader)
SHADER_LIBS := $(shell $(PKG_CONFIG) --libs mirage-shader)
SHADER_DIR := $(shell $(PKG_CONFIG) --variable=shaderdir mirage-shader)
MI_DIR := $(shell $(PKG_CONFIG) --variable=midir mirage-shader)

ifeq ($(SHADER_DIR),)
$(error pkg-config does not know mirage-shader: set PKG_CONFIG_PATH=<mirage prefix>/lib/pkgconfig)
endif

all: toon_material.so

# C++: inline functions hidden as well, so that only the DLLEXPORT entry points are exported.
toon_material.so: toon_material.cpp
	$(CXX) $(CXXFLAGS) $(SHADER_CFLAGS) -fvisibility-inlines-hidden -shared -fPIC $< -o $@ $(SHADER_LIBS)

install: toon_material.so toon_material.mi
	install -d $(DESTDIR)$(SHADER_DIR) $(DESTDIR)$(MI_DIR)
	install -m 755 toon_material.so $(DESTDIR)$(SHADER_DIR)/
	install -m 644 toon_material.mi $(DESTDIR)$(MI_DIR)/

clean:
	rm -f toon_material.so

.PHONY: all install clean

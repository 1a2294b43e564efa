# Builds lambert_lights.so against an installed mirage with pkg-config:
#
#     PKG_CONFIG_PATH=<mirage prefix>/lib/pkgconfig make
#     PKG_CONFIG_PATH=<mirage prefix>/lib/pkgconfig make install   # into mirage's own folders
#
# Without installing: mirage -L . -I . scene.mi
PKG_CONFIG ?= pkg-config
CC ?= cc
CFLAGS ?= -O2 -Wall -Wextra

SHADER_CFLAGS := $(shell $(PKG_CONFIG) --cflags mirage-shader)
SHADER_LIBS := $(shell $(PKG_CONFIG) --libs mirage-shader)
SHADER_DIR := $(shell $(PKG_CONFIG) --variable=shaderdir mirage-shader)
MI_DIR := $(shell $(PKG_CONFIG) --variable=midir mirage-shader)

ifeq ($(SHADER_DIR),)
$(error pkg-config does not know mirage-shader: set PKG_CONFIG_PATH=<mirage prefix>/lib/pkgconfig)
endif

all: lambert_lights.so

lambert_lights.so: lambert_lights.c
	$(CC) $(CFLAGS) $(SHADER_CFLAGS) -shared -fPIC $< -o $@ $(SHADER_LIBS)

install: lambert_lights.so lambert_lights.mi
	install -d $(DESTDIR)$(SHADER_DIR) $(DESTDIR)$(MI_DIR)
	install -m 755 lambert_lights.so $(DESTDIR)$(SHADER_DIR)/
	install -m 644 lambert_lights.mi $(DESTDIR)$(MI_DIR)/

clean:
	rm -f lambert_lights.so

.PHONY: all install clean

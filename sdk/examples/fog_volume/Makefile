# Builds fog_volume.so against an installed mirage with pkg-config:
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

all: fog_volume.so

fog_volume.so: fog_volume.c
	$(CC) $(CFLAGS) $(SHADER_CFLAGS) -shared -fPIC $< -o $@ $(SHADER_LIBS)

install: fog_volume.so fog_volume.mi
	install -d $(DESTDIR)$(SHADER_DIR) $(DESTDIR)$(MI_DIR)
	install -m 755 fog_volume.so $(DESTDIR)$(SHADER_DIR)/
	install -m 644 fog_volume.mi $(DESTDIR)$(MI_DIR)/

clean:
	rm -f fog_volume.so

.PHONY: all install clean

# Builds checker_texture.so against an installed mirage with pkg-config:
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

all: checker_texture.so

checker_texture.so: checker_texture.c
	$(CC) $(CFLAGS) $(SHADER_CFLAGS) -shared -fPIC $< -o $@ $(SHADER_LIBS)

install: checker_texture.so checker_texture.mi
	install -d $(DESTDIR)$(SHADER_DIR) $(DESTDIR)$(MI_DIR)
	install -m 755 checker_texture.so $(DESTDIR)$(SHADER_DIR)/
	install -m 644 checker_texture.mi $(DESTDIR)$(MI_DIR)/

clean:
	rm -f checker_texture.so

.PHONY: all install clean

# Builds link_demo.c against an installed mobshift through pkg-config
# (docs/install.md):
#   make PKG_CONFIG_PATH=PREFIX/lib/pkgconfig            shared: link_demo
#   make PKG_CONFIG_PATH=PREFIX/lib/pkgconfig static     static: link_demo_static
# The shared build records the library's folder (rpath), so it runs without
# LD_LIBRARY_PATH.
CC ?= cc
PKG_CONFIG ?= pkg-config
CFLAGS ?= -O2 -Wall -Wextra
export PKG_CONFIG_PATH

link_demo: link_demo.c
	$(CC) $(CFLAGS) $$($(PKG_CONFIG) --cflags mobshift) -o $@ $< \
	    $$($(PKG_CONFIG) --libs mobshift) -Wl,-rpath,$$($(PKG_CONFIG) --variable=libdir mobshift)

static: link_demo_static
link_demo_static: link_demo.c
	$(CC) $(CFLAGS) $$($(PKG_CONFIG) --cflags mobshift) -o $@ $< \
	    -Wl,-Bstatic -lmobshift -Wl,-Bdynamic $$($(PKG_CONFIG) --static --libs-only-other --libs-only-L mobshift) \
	    $$($(PKG_CONFIG) --static --libs-only-l mobshift | sed 's/-lmobshift//')

clean:
	rm -f link_demo link_demo_static

.PHONY: static clean

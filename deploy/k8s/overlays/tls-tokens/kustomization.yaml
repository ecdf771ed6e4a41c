# The base with TLS and bearer tokens, from two Secrets you create (deploy/README.md):
#   quadify-tls     tls.crt, tls.key (the server's certificate, naming the Service's DNS name and localhost)
#                   and ca.crt (the CA that signed it; the probes trust it)
#   quadify-tokens  tokens (accepted bearer tokens, one per line)
# kubectl apply -k deploy/k8s/overlays/tls-tokens
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - ../..
patches:
  - path: tls-tokens.yaml
    target:
      group: apps
      version: v1
      kind: Deployment
      name: quadify

# kubectl apply -k deploy/k8s          (plaintext; in-cluster clients only)
# kubectl apply -k deploy/k8s/overlays/tls-tokens   (TLS and bearer tokens from Secrets; deploy/README.md)
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - deployment.yaml
  - service.yaml
  - hpa.yaml
  - pdb.yaml
